#include "flexid/identify/amplitude_shift.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "flexid/ancf/simulate.h"
#include "flexid/identify/ancf_modulus.h"

namespace flexid::identify {

namespace {

/// The path's coordinate `axis` at k / rate for k = 0 .. duration * rate, linear between outputs.
Signal sampled(const ancf::MarkerPath<double, 2>& path, int axis, double duration_s, double rate_hz) {
  Signal s;
  const double h = path.t_s[1] - path.t_s[0];
  const long n = static_cast<long>(std::floor(duration_s * rate_hz)) + 1;
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / rate_hz;
    const size_t j = std::min(static_cast<size_t>(t / h), path.size() - 2);
    const double w = (t - path.t_s[j]) / h;
    s.t_s.push_back(t);
    s.value.push_back((1 - w) * path.position_m[j][axis] + w * path.position_m[j + 1][axis]);
    s.frame.push_back(k);
  }
  return s;
}

const FittedMode& nearest(const Identification& id, double f_hz) {
  size_t best = 0;
  for (size_t k = 1; k < id.modes.size(); ++k)
    if (std::abs(id.modes[k].fit.f_hz - f_hz) < std::abs(id.modes[best].fit.f_hz - f_hz)) best = k;
  return id.modes[best].fit;
}

/// The mode nearest f_hz in the simulated record of the experiment's coordinate `axis`.
FittedMode simulated_mode(const ancf::BeamExperiment& ex, int axis, double duration_s, double rate_hz, double f_hz,
                          const IdentifyOptions& options) {
  const ancf::MarkerPath<double, 2> path = ancf::simulate_marker(ex);
  if (path.size() < 3) throw std::invalid_argument("amplitude_shift: the simulated record is too short");
  const Identification sim = Identifier(options).identify(sampled(path, axis, duration_s, rate_hz));
  if (sim.modes.empty()) throw std::invalid_argument("amplitude_shift: no mode in the simulated decay");
  return nearest(sim, f_hz);
}

}  // namespace

AmplitudeShift amplitude_shift(const ancf::BeamExperiment& experiment, double E, const FittedMode& measured,
                               double duration_s, double rate_hz, int axis, const IdentifyOptions& options) {
  if (axis < 0 || axis > 1) throw std::invalid_argument("amplitude_shift: axis must be 0 (x) or 1 (y)");
  if (!(duration_s > 0) || !(rate_hz > 0) || !(E > 0))
    throw std::invalid_argument("amplitude_shift: duration, sample rate and Young's modulus must be positive");
  ancf::BeamExperiment ex = experiment;
  ex.structure.set_youngs_modulus_pa(E);
  ex.structure.damping = {2 * measured.sigma_per_s, 0.0};
  AmplitudeShift a;
  a.linear_f_hz = ancf_first_frequency<ancf::CantileverModel>(ex.structure, E).f1_hz;
  // At most the first 60 periods: beyond them a decay has shrunk (its shift with the square of the
  // amplitude), and a long record would cost its length in simulation twice over.
  duration_s = std::min(duration_s, 60.0 / a.linear_f_hz);
  ex.simulation.duration_s = duration_s;
  // Fixed steps (split only where Newton fails), as in the fit's model: the release and the nudged
  // run must take the same steps for the integrator's period error to cancel between them.
  ex.simulation.integrator.local_error_tolerance = std::numeric_limits<double>::infinity();
  a.linear_zeta = ex.structure.damping.alpha_per_s / (4 * M_PI * a.linear_f_hz);
  const FittedMode m = simulated_mode(ex, axis, duration_s, rate_hz, a.linear_f_hz, options);
  // The same model nudged from its equilibrium (amplitude 1e-5 of the length): what the integrator
  // and the sampling alone make of the linear values, taken off both.
  ancf::BeamExperiment small = ex;
  small.initial.shape = ancf::InitialShape::kTipVelocity;
  small.initial.tip_velocity_m_s = Eigen::Vector2d::Zero();
  small.initial.tip_velocity_m_s[axis] = 1e-5 * ex.structure.length_m * 2 * M_PI * a.linear_f_hz;
  const FittedMode m0 = simulated_mode(small, axis, duration_s, rate_hz, a.linear_f_hz, options);
  a.simulated_f_hz = m.f_hz;
  a.simulated_zeta = m.zeta;
  a.small_f_hz = m0.f_hz;
  a.small_zeta = m0.zeta;
  a.simulated_amplitude = m.amplitude;
  a.measured_amplitude = measured.amplitude;
  if (m.amplitude > 0 && measured.amplitude > 0) a.scale = std::pow(measured.amplitude / m.amplitude, 2);
  a.f_shift_hz = a.scale * (a.simulated_f_hz - a.small_f_hz);
  a.zeta_shift = a.scale * (a.simulated_zeta - a.small_zeta);
  std::ostringstream d;
  d << "the experiment's model released as experiment.yaml says (E " << E << " Pa, alpha " << 2 * measured.sigma_per_s
    << " 1/s) decays at " << a.simulated_f_hz << " Hz, zeta " << a.simulated_zeta << " (amplitude " << m.amplitude
    << "); nudged from its equilibrium: " << a.small_f_hz << " Hz, zeta " << a.small_zeta << " (linearised "
    << a.linear_f_hz << " Hz)";
  if (std::abs(a.scale - 1) > 1e-12) d << "; scaled by (measured / simulated amplitude)^2 = " << a.scale;
  a.description = d.str();
  return a;
}

}  // namespace flexid::identify
