#include "flexid/identify/ancf_modulus.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "flexid/ancf/cantilever_model.h"
#include "flexid/ancf/modal.h"
#include "flexid/ancf/plate_model.h"

namespace flexid::identify {

namespace {

/// f1 of `model` (built at the spec's E) with stiffness factor s = E / E_spec.
template <class Model>
AncfFrequency first_frequency(const Model& model, double s, const ancf::StaticOptions& statics) {
  ancf::Parameters<double> p = model.nominal_parameters();
  p.stiffness_factor = s;
  AncfFrequency out;
  Eigen::VectorXd q = model.reference_configuration();
  if (model.spec().gravity_m_s2.norm() > 0.0) {
    ancf::StaticSummary ss;
    const auto no_force = Eigen::Matrix<double, Model::kDim, 1>::Zero().eval();
    q = ancf::solve_static<Model, double>(model, p, model.tip_load(no_force), q, statics, &ss);
    out.newton_iterations = ss.newton_iterations;
  }
  const Eigen::Matrix<double, Model::kDim, 1> m = model.template marker_position<double>(q);
  out.marker_m.head<Model::kDim>() = m;
  out.f1_hz = ancf::linearized_modes(model, q, p, 1).front().f_hz;
  return out;
}

// Keeps the root of g (increasing in x) bracketed: lo with g < 0, hi with g > 0.
struct Bracket {
  bool valid = false;
  double lo = 0.0, hi = 0.0;
  void update(double x0, double g0, double x1, double g1) {
    if ((g0 < 0) != (g1 < 0)) {
      valid = true;
      lo = g0 < 0 ? x0 : x1;
      hi = g0 < 0 ? x1 : x0;
    } else if (valid) {
      (g1 < 0 ? lo : hi) = x1;
    }
  }
  double clamp(double x) const {
    return valid && !(x > std::min(lo, hi) && x < std::max(lo, hi)) ? 0.5 * (lo + hi) : x;
  }
};

}  // namespace

template <class Model>
AncfFrequency ancf_first_frequency(const typename Model::Spec& spec, double E, const ancf::StaticOptions& statics) {
  if (!(E > 0.0)) throw std::invalid_argument(std::string(Model::kName) + " f1: Young's modulus must be positive");
  const Model model(spec);
  return first_frequency(model, E / spec.reference_youngs_modulus_pa(), statics);
}

template <class Model>
AncfModulus ancf_youngs_modulus(const typename Model::Spec& spec, double f1, const ancf::StaticOptions& statics) {
  const std::string what = std::string(Model::kName) + " E";
  if (!(f1 > 0.0 && std::isfinite(f1))) throw std::invalid_argument(what + ": the frequency must be positive");
  const double E_spec = spec.reference_youngs_modulus_pa();
  AncfModulus r;
  // Without gravity: (s K - omega^2 M) phi = 0 about the undeformed structure, so omega(s) = sqrt(s) omega(1).
  typename Model::Spec weightless = spec;
  weightless.gravity_m_s2.setZero();
  const double f_ref = first_frequency(Model(weightless), 1.0, statics).f1_hz;
  ++r.evaluations;
  r.no_gravity_pa = E_spec * (f1 / f_ref) * (f1 / f_ref);
  if (spec.gravity_m_s2.norm() == 0.0) {
    r.youngs_modulus_pa = r.no_gravity_pa;
    return r;
  }
  // With gravity: a safeguarded secant on g(x) = ln f1(e^x E_spec) - ln f1, x = ln s.
  const Model model(spec);
  const double lf = std::log(f1), tolerance = std::max(1e-8, 10.0 * statics.tolerance);
  auto g = [&](double x, double* sag) {
    const AncfFrequency af = first_frequency(model, std::exp(x), statics);
    ++r.evaluations;
    *sag = -af.marker_m.y();
    return std::log(af.f1_hz) - lf;
  };
  // From the experiment's own E, usually near the answer. (From the no-gravity value, which for a rod
  // sagging by a third of its length lies a factor ~16 low, the search once returned 415 GPa for a
  // 188 GPa decay of the coverage study's rod.)
  double x0 = 0.0, sag = 0.0;
  double g0 = g(x0, &sag);
  double slope = 0.5;  // the no-gravity slope; gravity's sag makes it smaller
  Bracket bracket;
  double x1 = x0 - std::clamp(g0 / slope, -0.7, 0.7);
  for (int it = 0; it < 40; ++it) {
    // Converged: g below the tolerance, or the root bracketed within 1e-9 in ln E (where g is the
    // static solve's noise: ~1e-7 in ln f on 32 elements, above the tolerance).
    if (std::abs(g0) < tolerance || (bracket.valid && std::abs(bracket.hi - bracket.lo) < 1e-9)) {
      // d ln f1 / d ln E at the root by a step of 1e-3 (the last secant step can be too short for it:
      // its difference of g is then the static solve's noise).
      double unused = 0.0;
      r.youngs_modulus_pa = E_spec * std::exp(x0);
      r.log_slope = (g(x0 + 1e-3, &unused) - g0) / 1e-3;
      r.marker_sag_m = sag;
      return r;
    }
    double sag1 = 0.0;
    const double g1 = g(x1, &sag1);
    if (std::abs(x1 - x0) > 1e-6 && g1 != g0) {  // shorter steps measure the noise, not the slope
      const double sl = (g1 - g0) / (x1 - x0);
      if (sl > 1e-3 && sl < 10.0) slope = sl;
    }
    bracket.update(x0, g0, x1, g1);
    x0 = x1;
    g0 = g1;
    sag = sag1;
    x1 = bracket.clamp(x0 - std::clamp(g0 / slope, -0.7, 0.7));
  }
  throw std::runtime_error(what + ": the root find did not converge in 40 evaluations");
}

template <class Model>
std::vector<ModulusEstimate> ancf_modulus_estimates(const typename Model::Spec& spec, double f1, double f1_std,
                                                    const ancf::StaticOptions& statics, bool with_no_gravity) {
  const AncfModulus m = ancf_youngs_modulus<Model>(spec, f1, statics);
  const std::string prefix = Model::kDim == 3 ? "ancf_plate" : "ancf";
  const std::string tail = Model::kDim == 3 ? " (E22, E12 scaled with E11)" : "";
  std::vector<ModulusEstimate> out;
  auto add = [&](const std::string& name, const std::string& desc, double E, double log_slope) {
    ModulusEstimate e;
    e.method = prefix + name;
    e.description = desc;
    e.youngs_modulus_pa = E;
    // E ~ f^(1 / log_slope): sigma_E / E = sigma_f / (f log_slope).
    e.std_from_frequency_pa = E * f1_std / (f1 * log_slope);
    e.std_pa = e.std_from_frequency_pa;
    e.log_slope = log_slope;
    out.push_back(e);
  };
  if (with_no_gravity)
    add("_no_gravity", std::string("first eigenfrequency of the undeformed ANCF ") + Model::kName +
                           " with the tip body, no gravity: E = E_yaml (f1 / f1(E_yaml))^2",
        m.no_gravity_pa, 0.5);
  if (spec.gravity_m_s2.norm() > 0.0)
    add("_gravity_equilibrium",
        std::string("first eigenfrequency of the ANCF ") + Model::kName +
            " linearised about its static equilibrium under gravity, solved for E" + tail,
        m.youngs_modulus_pa, m.log_slope);
  return out;
}

#define FLEXID_INSTANTIATE(Model)                                                                               \
  template AncfFrequency ancf_first_frequency<Model>(const Model::Spec&, double, const ancf::StaticOptions&);   \
  template AncfModulus ancf_youngs_modulus<Model>(const Model::Spec&, double, const ancf::StaticOptions&);      \
  template std::vector<ModulusEstimate> ancf_modulus_estimates<Model>(const Model::Spec&, double, double,       \
                                                                      const ancf::StaticOptions&, bool);
FLEXID_INSTANTIATE(ancf::CantileverModel)
FLEXID_INSTANTIATE(ancf::PlateModel)
#undef FLEXID_INSTANTIATE

}  // namespace flexid::identify
