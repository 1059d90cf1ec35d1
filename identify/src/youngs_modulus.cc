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

UncertaintyBudget frequency_budget(double f1_std_hz) {
  UncertaintyBudget b;
  b.parameters = {"f_hz"};
  UncertaintyComponent c;
  c.name = "statistical";
  c.kind = "A";
  c.description = "f1's standard error";
  c.std = Eigen::VectorXd::Constant(1, f1_std_hz);
  b.components.push_back(c);
  b.white_noise_std = c.std;
  return b;
}

std::vector<ModulusEstimate> youngs_modulus_estimates(const ancf::CantileverSpec& spec, double f1, double f1_std,
                                                      const SpecTolerances& tol) {
  return youngs_modulus_estimates(spec, f1, frequency_budget(f1_std), tol);
}

namespace {

using Method = std::function<double(const ancf::CantileverSpec&, double)>;

UncertaintyComponent one(const std::string& name, const std::string& kind, const std::string& description, double v) {
  UncertaintyComponent c;
  c.name = name;
  c.kind = kind;
  c.description = description;
  c.std = Eigen::VectorXd::Constant(1, v);
  return c;
}

double rss(const UncertaintyBudget& b, const std::function<bool(const UncertaintyComponent&)>& which) {
  double v = 0;
  for (const UncertaintyComponent& c : b.components)
    if (which(c)) v += c.std.squaredNorm();
  return std::sqrt(v);
}

/// E's budget from f1's: each f1 component through dE/df (a model component exactly).
void add_frequency_components(const ancf::CantileverSpec& spec, double f1, const UncertaintyBudget& f1_budget,
                              const Method& method, double log_slope, ModulusEstimate* e) {
  const int i = f1_budget.index("f_hz");
  if (i < 0) throw std::invalid_argument("youngs_modulus_estimates: f1's budget has no parameter f_hz");
  for (const UncertaintyComponent& fc : f1_budget.components) {
    const double cf = fc.std[i];
    UncertaintyComponent c = fc;
    c.std = Eigen::VectorXd::Constant(1, fc.kind == "model" && cf != 0
                                             ? method(spec, f1 + cf) - e->youngs_modulus_pa
                                             : e->youngs_modulus_pa * cf / (f1 * log_slope));
    e->budget.components.push_back(c);
  }
  if (f1_budget.white_noise_std.size() > i)
    e->budget.white_noise_std =
        Eigen::VectorXd::Constant(1, e->youngs_modulus_pa * f1_budget.white_noise_std[i] / (f1 * log_slope));
}

/// Each input's tolerance by central differences of the method.
void add_input_components(const ancf::CantileverSpec& spec, double f1, const SpecTolerances& tol,
                          const Method& method, ModulusEstimate* e) {
  for (const InputTolerance& t : spec_input_tolerances(spec, tol)) {
    double d = 0;
    if (t.std > 0) {
      ancf::CantileverSpec a = spec, b = spec;
      perturb_spec(&a, t.name, t.std);
      perturb_spec(&b, t.name, -t.std);
      d = 0.5 * (method(a, f1) - method(b, f1));  // dE/dp * sigma_p
    }
    e->budget.components.push_back(input_component(t, Eigen::VectorXd::Constant(1, d), "the experiment's " + t.name));
  }
}

void finish(ModulusEstimate* e) {
  const UncertaintyBudget& b = e->budget;
  e->std_from_frequency_pa = rss(b, [](const UncertaintyComponent& c) {
    return c.name == "statistical" || c.name == "frame_rate" || c.name == "amplitude";
  });
  e->std_from_geometry_pa = rss(b, [](const UncertaintyComponent& c) { return c.kind == "B" && c.name != "frame_rate"; });
  e->std_pa = b.total()[0];
}

}  // namespace

std::vector<ModulusEstimate> youngs_modulus_estimates(const ancf::CantileverSpec& spec, double f1,
                                                      const UncertaintyBudget& f1_budget, const SpecTolerances& tol) {
  std::vector<ModulusEstimate> out;
  auto add = [&](const std::string& name, const std::string& desc, const Method& method, double log_slope) {
    ModulusEstimate e;
    e.method = name;
    e.description = desc;
    e.youngs_modulus_pa = method(spec, f1);
    e.budget.parameters = {"youngs_modulus_pa"};
    add_frequency_components(spec, f1, f1_budget, method, log_slope, &e);
    add_input_components(spec, f1, tol, method, &e);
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
    ancf::CantileverSpec fine = spec;
    fine.elements = 2 * spec.elements;
    out.back().budget.components.push_back(
        one("discretisation", "model",
            "the ANCF model on " + std::to_string(fine.elements) + " elements instead of " +
                std::to_string(spec.elements) + ": the shift of E",
            method(fine, f1) - out.back().youngs_modulus_pa));
  }
  const ModulusEstimate& best = out.back();
  for (size_t k = 0; k + 1 < out.size(); ++k) {
    std::string left_out = spec.tip_body && k == 0 ? "the tip body" : "";
    if (spec.gravity_m_s2.norm() > 0) left_out += left_out.empty() ? "gravity" : " and gravity";
    out[k].budget.components.push_back(one("formula", "model",
                                           "what the formula leaves out (" + left_out + "): the most complete estimate (" +
                                               best.method + ") minus this one",
                                           best.youngs_modulus_pa - out[k].youngs_modulus_pa));
  }
  for (ModulusEstimate& e : out) finish(&e);
  return out;
}

}  // namespace flexid::identify
