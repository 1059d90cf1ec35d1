#include "flexid/ancf/statics.h"

#include <stdexcept>

namespace flexid::ancf {

void StaticOptions::validate() const {
  if (initial_load_steps < 1) throw std::invalid_argument("statics: initial_load_steps must be >= 1");
  if (max_newton_iterations < 1) throw std::invalid_argument("statics: max_newton_iterations must be >= 1");
  if (!(tolerance > 0.0)) throw std::invalid_argument("statics: tolerance must be positive");
  if (!(min_load_increment > 0.0 && min_load_increment < 1.0))
    throw std::invalid_argument("statics: min_load_increment must be in (0, 1)");
}

std::string StaticSummary::brief_report() const {
  std::ostringstream s;
  s << load_steps << " load steps (" << rejected_load_steps << " rejected), " << newton_iterations
    << " Newton iterations";
  return s.str();
}

}  // namespace flexid::ancf
