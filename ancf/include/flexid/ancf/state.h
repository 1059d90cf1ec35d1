// The evolving state of a model: coordinates, velocities, time.
#pragma once

#include "flexid/ancf/scalar.h"

namespace flexid::ancf {

/// q [m, -], dq/dt [m/s, 1/s], t [s]. The model it belongs to is constant and held elsewhere.
template <typename T>
struct State {
  VectorX<T> q;
  VectorX<T> v;
  double t = 0.0;
};

}  // namespace flexid::ancf
