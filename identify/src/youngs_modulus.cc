#include "flexid/identify/youngs_modulus.h"

#include <cmath>
#include <functional>
#include <stdexcept>

#include "flexid/ancf/cantilever_model.h"
#include "flexid/identify/ancf_modulus.h"
#include "flexid/identify/cantilever_frequency.h"
#include "flexid/identify/material.h"

namespace flexid::identify {

namespace {
constexpr double kLambda1 = 1.8751040687119611;

double eq2(const ancf::CantileverSpec& s, double f1_hz, double lambda) {
  return youngs_modulus_from_frequency(2 * M_PI * f1_hz, lambda, s.density_kg_m3, s.section.area_m2(), s.length_m,
                                       s.section.second_moment_m4());
}
}  // namespace

double youngs_modulus_bare(const ancf::CantileverSpec& s, double f1_hz) { return eq2(s, f1_hz, kLambda1); }

double youngs_modulus_tip_body(const ancf::CantileverSpec& s, double f1_hz) {
  if (!s.tip_body) return youngs_modulus_bare(s, f1_hz);
  const double m_beam = s.mass_per_length_kg_m() * s.length_m;
  const ancf::TipBodySpec& t = *s.tip_body;
  const double mu = t.mass_kg / m_beam;
  const double j = (t.inertia_kg_m2 + t.mass_kg * t.com_offset_m.squaredNorm()) / (m_beam * s.length_m * s.length_m);
  return eq2(s, f1_hz, cantilever_frequency_parameters(mu, j, 1).front());
}

std::vector<ModulusEstimate> youngs_modulus_estimates(const ancf::CantileverSpec& spec, double f1, double f1_std,
                                                      const SpecTolerances& tol) {
  using Method = std::function<double(const ancf::CantileverSpec&, double)>;
  std::vector<ModulusEstimate> out;
  auto add = [&](const std::string& name, const std::string& desc, const Method& method, double log_slope) {
    ModulusEstimate e;
    e.method = name;
    e.description = desc;
    e.youngs_modulus_pa = method(spec, f1);
    // E ~ f^(1 / log_slope): sigma_E / E = sigma_f / (f log_slope).
    e.std_from_frequency_pa = e.youngs_modulus_pa * f1_std / (f1 * log_slope);
    double var_geo = 0;
    for (const InputTolerance& t : spec_input_tolerances(spec, tol)) {
      if (!(t.std > 0)) continue;
      ancf::CantileverSpec a = spec, b = spec;
      perturb_spec(&a, t.name, t.std);
      perturb_spec(&b, t.name, -t.std);
      const double d = 0.5 * (method(a, f1) - method(b, f1));  // dE/dp * sigma_p, central difference
      var_geo += d * d;
    }
    e.std_from_geometry_pa = std::sqrt(var_geo);
    e.std_pa = std::hypot(e.std_from_frequency_pa, e.std_from_geometry_pa);
    out.push_back(e);
  };
  add("eq2_bare_cantilever", "the paper's eq. (2) with beta L = 1.8751: no tip body, no gravity", youngs_modulus_bare, 0.5);
  if (spec.tip_body)
    add("frequency_equation_tip_body",
        "exact clamped-free frequency equation with the tip mass and its rotary inertia about the beam end; no gravity",
        youngs_modulus_tip_body, 0.5);
  if (spec.gravity_m_s2.norm() > 0) {
    const AncfModulus g = ancf_youngs_modulus<ancf::CantileverModel>(spec, f1);
    auto method = [](const ancf::CantileverSpec& s, double f) {
      return ancf_youngs_modulus<ancf::CantileverModel>(s, f).youngs_modulus_pa;
    };
    add("ancf_gravity_equilibrium",
        "first eigenfrequency of the ANCF model linearised about its static equilibrium under gravity, solved for E",
        method, g.log_slope);
  }
  return out;
}

}  // namespace flexid::identify
