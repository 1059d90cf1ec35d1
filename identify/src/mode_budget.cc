#include "flexid/identify/mode_budget.h"

namespace flexid::identify {

namespace {
InputTolerance frame_rate_tolerance(const SpecTolerances& tolerances) {
  for (const InputTolerance& t : measurement_input_tolerances(tolerances, 0, false))
    if (t.name == "frame_rate") return t;
  return {};
}
}  // namespace

UncertaintyBudget mode_budget(const FittedMode& m, const SpecTolerances& tolerances, const AmplitudeShift* shift) {
  UncertaintyBudget b;
  b.parameters = {"f_hz", "zeta"};
  b.white_noise_std = Eigen::Vector2d(m.f_std_hz, m.zeta_std);
  UncertaintyComponent stat;
  stat.name = "statistical";
  stat.kind = "A";
  stat.description = "the damped-sinusoid fit's standard errors, robust to correlated residuals (AR(1) prewhitened Newey-West)";
  stat.std = Eigen::Vector2d(m.f_std_robust_hz, m.zeta_std_robust);
  b.statistical_covariance = stat.std.cwiseAbs2().asDiagonal();
  b.components.push_back(stat);

  const InputTolerance fr = frame_rate_tolerance(tolerances);
  b.components.push_back(
      input_component(fr, Eigen::Vector2d(m.f_hz * fr.std, 0.0),
                      "the frames per second: every time scales with it, f by the same factor, zeta not at all"));

  if (shift) {
    UncertaintyComponent a;
    a.name = "amplitude";
    a.kind = "model";
    a.description = "the decay's amplitude: the shift to the linear (small-vibration) values on the model; " +
                    shift->description;
    a.std = Eigen::Vector2d(-shift->f_shift_hz, -shift->zeta_shift);
    b.components.push_back(a);
  }
  return b;
}

}  // namespace flexid::identify
