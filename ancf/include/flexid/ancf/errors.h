// Errors thrown by flexid::ancf at its boundary. apps/ turns them into one-line messages, exit 2.
#pragma once

#include <stdexcept>
#include <string>

namespace flexid::ancf {

/// A model description that cannot be simulated (a negative length, no elements, ...).
class ModelError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A simulation or static solve that failed: Newton did not converge, a state became non-finite,
/// the strain left the range of the model. The message gives the time (or load factor) reached
/// and the residual.
class SimulationError : public std::runtime_error {
 public:
  SimulationError(const std::string& what, double time_reached)
      : std::runtime_error(what), time_reached_(time_reached) {}
  /// The simulated time [s] (for a static solve: the load factor) at which the failure happened.
  double time_reached() const { return time_reached_; }

 private:
  double time_reached_;
};

}  // namespace flexid::ancf
