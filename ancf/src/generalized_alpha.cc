#include "flexid/ancf/generalized_alpha.h"

#include <stdexcept>


namespace flexid::ancf {

void IntegratorOptions::validate() const {
  if (!(step_s > 0.0) || !std::isfinite(step_s)) throw std::invalid_argument("integrator step_s must be positive");
  if (!(spectral_radius >= 0.0 && spectral_radius <= 1.0))
    throw std::invalid_argument("integrator spectral_radius must be in [0, 1]");
  if (!(tolerance > 0.0)) throw std::invalid_argument("integrator tolerance must be positive");
  if (max_newton_iterations < 1) throw std::invalid_argument("integrator max_newton_iterations must be >= 1");
  if (!(slow_contraction > 0.0 && slow_contraction < 1.0))
    throw std::invalid_argument("integrator slow_contraction must be in (0, 1)");
  if (tangent_reuse_steps < 0) throw std::invalid_argument("integrator tangent_reuse_steps must be >= 0");
  if (!(min_step_s > 0.0) || !std::isfinite(min_step_s)) throw std::invalid_argument("integrator min_step_s must be positive");
  if (!(local_error_tolerance > 0.0)) throw std::invalid_argument("integrator local_error_tolerance must be positive");
}

std::string IntegratorSummary::brief_report() const {
  std::ostringstream s;
  s << steps << " steps, " << newton_iterations << " Newton iterations ("
    << (steps ? static_cast<double>(newton_iterations) / steps : 0.0) << " per step), " << factorizations
    << " factorisations, " << residual_evaluations << " residual evaluations; " << substepped_steps
    << " steps split";
  if (substepped_steps > 0)
    s << " (" << substeps << " substeps, " << rejected_substeps << " rejected by the error estimate)";
  s << ", smallest step " << smallest_step_s << " s";
  return s.str();
}

}  // namespace flexid::ancf
