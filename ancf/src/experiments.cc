#include "flexid/ancf/experiments.h"

namespace flexid::ancf {

const char* structure_name(const AnyExperiment& experiment) {
  return std::visit([](const auto& e) { return std::decay_t<decltype(e)>::Model::kName; }, experiment);
}

}  // namespace flexid::ancf
