// The scalar types ancf's templates are compiled for: double, and the dual numbers the fit
// differentiates whole simulations with (ceres::Jet<double, N>), named here without including Ceres.
#pragma once

namespace ceres {
template <typename T, int N>
struct Jet;
}  // namespace ceres

namespace flexid::ancf {

/// A dual number with N derivative parts (ceres::Jet; ancf reads its `.a` and `.v` only, scalar.h).
template <int N>
using Jet = ceres::Jet<double, N>;

/// The largest number of derivative parts ancf is compiled for (the fit's simulated unknowns).
inline constexpr int kMaxJetParts = 4;

}  // namespace flexid::ancf

/// X(T) for every scalar type whose instantiations ancf's .cc files hold: the list the templated
/// physics is compiled for. Another T needs its instantiations added there.
#define FLEXID_ANCF_FOR_EACH_SCALAR(X) \
  X(double)                            \
  X(::flexid::ancf::Jet<2>)            \
  X(::flexid::ancf::Jet<3>)            \
  X(::flexid::ancf::Jet<4>)
