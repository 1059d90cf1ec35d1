#include "flexid/identify/youngs_modulus.h"

#include <cmath>
#include <functional>
#include <stdexcept>

#include "flexid/ancf/cantilever_model.h"
#include "flexid/ancf/modal.h"
#include "flexid/ancf/statics.h"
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

namespace {
double first_frequency(const ancf::CantileverSpec& spec, double E, double* sag) {
  ancf::CantileverSpec s = spec;
  s.youngs_modulus_pa = E;
  const ancf::CantileverModel model(s);
  const ancf::Parameters<double> p = model.nominal_parameters();
  const Eigen::VectorXd q =
      ancf::solve_static<ancf::CantileverModel, double>(model, p, Eigen::Vector2d::Zero(), model.straight_configuration());
  if (sag) *sag = -model.tip_coordinates<double>(q)[1];
  return ancf::linearized_modes(model, q, p, 1).front().f_hz;
}
}  // namespace

double first_frequency_gravity_aware(const ancf::CantileverSpec& spec, double E) {
  return first_frequency(spec, E, nullptr);
}

GravityAwareModulus youngs_modulus_gravity_aware(const ancf::CantileverSpec& spec, double f1, double e0) {
  if (!(f1 > 0 && e0 > 0)) throw std::invalid_argument("gravity-aware E: positive frequency and start");
  GravityAwareModulus r;
  const double lf = std::log(f1);
  double x0 = std::log(e0);
  double g0 = std::log(first_frequency(spec, e0, nullptr)) - lf;
  ++r.evaluations;
  double slope = 0.5;  // f ~ sqrt(E) without gravity
  double x1 = x0 - g0 / slope;
  for (int it = 0; it < 40; ++it) {
    double sag = 0;
    const double g1 = std::log(first_frequency(spec, std::exp(x1), &sag)) - lf;
    ++r.evaluations;
    if (x1 != x0 && g1 != g0) slope = (g1 - g0) / (x1 - x0);
    if (std::abs(g1) < 1e-8) {  // the static solve (tolerance 1e-11) leaves ~1e-9 of noise in ln f
      r.youngs_modulus_pa = std::exp(x1);
      r.log_slope = slope;
      r.tip_sag_m = sag;
      return r;
    }
    if (!(slope > 0.01 && slope < 10)) slope = 0.5;
    x0 = x1;
    g0 = g1;
    x1 = x1 - g1 / slope;
  }
  throw std::runtime_error("gravity-aware E: the root find did not converge");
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
    auto vary = [&](double tolerance, const std::function<void(ancf::CantileverSpec&, double)>& apply) {
      if (!(tolerance > 0)) return;
      ancf::CantileverSpec a = spec, b = spec;
      apply(a, tolerance);
      apply(b, -tolerance);
      const double d = 0.5 * (method(a, f1) - method(b, f1));  // dE/dp * sigma_p, central difference
      var_geo += d * d;
    };
    vary(tol.length_m, [](ancf::CantileverSpec& s, double h) { s.length_m += h; });
    vary(tol.density_kg_m3, [](ancf::CantileverSpec& s, double h) { s.density_kg_m3 += h; });
    if (spec.section.shape == ancf::CrossSection::Shape::kCircle) {
      vary(tol.diameter_m, [](ancf::CantileverSpec& s, double h) { s.section.diameter_m += h; });
    } else {
      vary(tol.width_m, [](ancf::CantileverSpec& s, double h) { s.section.width_m += h; });
      vary(tol.thickness_m, [](ancf::CantileverSpec& s, double h) { s.section.thickness_m += h; });
    }
    if (spec.tip_body) vary(tol.tip_mass_kg, [](ancf::CantileverSpec& s, double h) {
        ancf::TipBodySpec t = s.tip_body.value();
        t.mass_kg += h;
        s.tip_body = t;
      });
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
    const double e_start = youngs_modulus_tip_body(spec, f1);
    const GravityAwareModulus g = youngs_modulus_gravity_aware(spec, f1, e_start);
    auto method = [e_start](const ancf::CantileverSpec& s, double f) {
      return youngs_modulus_gravity_aware(s, f, e_start).youngs_modulus_pa;
    };
    add("ancf_gravity_equilibrium",
        "first eigenfrequency of the ANCF model linearised about its static equilibrium under gravity, solved for E",
        method, g.log_slope);
  }
  return out;
}

}  // namespace flexid::identify
