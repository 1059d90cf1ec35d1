// The model parameters that a fit varies, as scalars that may carry derivatives.
#pragma once

namespace flexid::ancf {

/// Parameters of a simulation of type T (double, or ceres::Jet in a fit, so that the whole
/// simulation is differentiated with respect to them). Everything else in a model is a constant
/// double. Elastic forces are linear in Young's modulus, so E enters as a factor on the model's E.
template <typename T>
struct Parameters {
  T stiffness_factor = T(1.0);  ///< E / E_model [-]: multiplies EA and EI
  T alpha_per_s = T(0.0);       ///< Rayleigh mass-proportional coefficient alpha [1/s]: D = alpha M + beta K
  T beta_s = T(0.0);            ///< Rayleigh stiffness-proportional coefficient beta [s]
  T tip_mass_factor = T(1.0);   ///< m / m_model [-]: multiplies the tip body's mass and rotary inertia
};

}  // namespace flexid::ancf
