#include "flexid/identify/plate_modulus.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "flexid/ancf/plate_modal.h"

namespace flexid::identify {

namespace {

/// f1 of `model` (built at the spec's E11) with stiffness factor s = E / E11.
PlateFrequency first_frequency(const ancf::PlateModel& model, double s, const ancf::StaticOptions& statics) {
  ancf::Parameters<double> p = model.nominal_parameters();
  p.stiffness_factor = s;
  PlateFrequency out;
  Eigen::VectorXd q = model.flat_configuration();
  if (model.spec().gravity_m_s2.norm() > 0.0) {
    ancf::StaticSummary ss;
    q = ancf::solve_static<ancf::PlateModel, double>(model, p, ancf::PlateLoad{}, model.flat_configuration(), statics,
                                                     &ss);
    out.newton_iterations = ss.newton_iterations;
  }
  out.marker_m = model.marker_position<double>(q);
  out.f1_hz = ancf::linearized_modes(model, q, p, 1).front().f_hz;
  return out;
}

}  // namespace

PlateFrequency plate_first_frequency(const ancf::PlateSpec& spec, double E, const ancf::StaticOptions& statics) {
  if (!(E > 0.0)) throw std::invalid_argument("plate f1: Young's modulus must be positive");
  const ancf::PlateModel model(spec);
  return first_frequency(model, E / spec.material.E11_pa, statics);
}

PlateModulus plate_youngs_modulus(const ancf::PlateSpec& spec, double f1, const ancf::StaticOptions& statics) {
  if (!(f1 > 0.0 && std::isfinite(f1))) throw std::invalid_argument("plate E: the frequency must be positive");
  const double E_spec = spec.material.E11_pa;
  PlateModulus r;
  // Without gravity: (s K - omega^2 M) phi = 0 about the flat plate, so omega(s) = sqrt(s) omega(1).
  ancf::PlateSpec flat = spec;
  flat.gravity_m_s2.setZero();
  const ancf::PlateModel flat_model(flat);
  const double f_ref = first_frequency(flat_model, 1.0, statics).f1_hz;
  ++r.evaluations;
  r.no_gravity_pa = E_spec * (f1 / f_ref) * (f1 / f_ref);
  if (spec.gravity_m_s2.norm() == 0.0) {
    r.youngs_modulus_pa = r.no_gravity_pa;
    r.log_slope = 0.5;
    return r;
  }
  // With gravity: a safeguarded secant on g(x) = ln f1(e^x E_spec) - ln f1, x = ln s.
  const ancf::PlateModel model(spec);
  const double lf = std::log(f1);
  auto g = [&](double x, double* sag) {
    const PlateFrequency pf = first_frequency(model, std::exp(x), statics);
    ++r.evaluations;
    if (sag) *sag = -pf.marker_m.y();
    return std::log(pf.f1_hz) - lf;
  };
  double x0 = std::log(r.no_gravity_pa / E_spec), sag = 0.0;
  double g0 = g(x0, &sag);
  double slope = 0.5;  // the no-gravity slope; gravity's sag makes it smaller
  bool bracketed = false;
  double lo = 0, hi = 0;  // g(lo) < 0 < g(hi) once bracketed (f1 rises with E)
  double x1 = x0 - std::clamp(g0 / slope, -0.7, 0.7);
  for (int it = 0; it < 40; ++it) {
    if (std::abs(g0) < 1e-7) {
      r.youngs_modulus_pa = E_spec * std::exp(x0);
      r.log_slope = slope;
      r.marker_sag_m = sag;
      return r;
    }
    double sag1 = 0.0;
    const double g1 = g(x1, &sag1);
    if (x1 != x0 && g1 != g0) {
      const double sl = (g1 - g0) / (x1 - x0);
      if (sl > 1e-3 && sl < 10.0) slope = sl;
    }
    // Keep the bracket of the root.
    if ((g0 < 0) != (g1 < 0)) {
      bracketed = true;
      lo = g0 < 0 ? x0 : x1;
      hi = g0 < 0 ? x1 : x0;
    } else if (bracketed) {
      (g1 < 0 ? lo : hi) = x1;
    }
    x0 = x1;
    g0 = g1;
    sag = sag1;
    x1 = x0 - std::clamp(g0 / slope, -0.7, 0.7);
    if (bracketed && !(x1 > std::min(lo, hi) && x1 < std::max(lo, hi))) x1 = 0.5 * (lo + hi);
  }
  throw std::runtime_error("plate E: the root find did not converge in 40 evaluations");
}

std::vector<ModulusEstimate> plate_youngs_modulus_estimates(const ancf::PlateSpec& spec, double f1, double f1_std,
                                                            const ancf::StaticOptions& statics) {
  const PlateModulus m = plate_youngs_modulus(spec, f1, statics);
  std::vector<ModulusEstimate> out;
  auto add = [&](const std::string& name, const std::string& desc, double E, double log_slope) {
    ModulusEstimate e;
    e.method = name;
    e.description = desc;
    e.youngs_modulus_pa = E;
    // E ~ f^(1 / log_slope): sigma_E / E = sigma_f / (f log_slope).
    e.std_from_frequency_pa = E * f1_std / (f1 * log_slope);
    e.std_from_geometry_pa = 0.0;
    e.std_pa = e.std_from_frequency_pa;
    out.push_back(e);
  };
  add("ancf_plate_no_gravity",
      "first eigenfrequency of the flat ANCF plate with the tip body, no gravity: E = E_yaml (f1 / f1(E_yaml))^2", m.no_gravity_pa,
      0.5);
  if (spec.gravity_m_s2.norm() > 0.0)
    add("ancf_plate_gravity_equilibrium",
        "first eigenfrequency of the ANCF plate linearised about its static equilibrium under gravity, solved for E "
        "(E22, E12 scaled with E11)",
        m.youngs_modulus_pa, m.log_slope);
  return out;
}

}  // namespace flexid::identify
