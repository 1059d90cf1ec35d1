#include "flexid/identify/modulus_estimates.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <thread>
#include <utility>
#include <vector>

#include "flexid/identify/ancf_modulus.h"
#include "flexid/identify/tolerances.h"

namespace flexid::identify {

namespace {

// Each plate input's tolerance through both ANCF methods, the spec moved by +-1 sigma: the no-gravity
// estimate exactly (E_ref (f1 / f1(E_ref))^2 at the moved spec without gravity: one eigenproblem), the
// gravity-aware one to first order, -E d ln f1(E) / (d ln f1 / d ln E) at the estimate (one static
// solve and eigenproblem instead of a root find: tests/identify/ancf_modulus_test.cc checks it
// against the root find at the moved specs).
// The discretisation the same way: the mesh twice as fine in each direction (a model component).
void add_plate_model_components(const ancf::PlateExperiment& plate, double f1, const SpecTolerances& tolerances,
                                std::vector<ModulusEstimate>* out) {
  const ancf::PlateSpec& spec = plate.structure;
  const ancf::StaticOptions& statics = plate.simulation.statics;
  const bool gravity = spec.gravity_m_s2.norm() > 0;
  const double e_no_gravity = out->front().youngs_modulus_pa, e_best = out->back().youngs_modulus_pa;
  const double log_slope = gravity ? out->back().log_slope : 0.5;  // the gravity-aware estimate's, at its root
  auto no_gravity_e = [&](ancf::PlateSpec s) {
    s.gravity_m_s2.setZero();
    const double r = f1 / ancf_first_frequency<ancf::PlateModel>(s, e_no_gravity, statics).f1_hz;
    return e_no_gravity * r * r;
  };
  auto log_f = [&](const ancf::PlateSpec& s) {
    return std::log(ancf_first_frequency<ancf::PlateModel>(s, e_best, statics).f1_hz);
  };
  const std::vector<InputTolerance> inputs = spec_input_tolerances(spec, tolerances);
  std::vector<std::pair<double, double>> d(inputs.size(), {0.0, 0.0});  // (no gravity, gravity-aware)
  // The refined mesh first (the longest job), then the inputs, on the machine's cores.
  ancf::PlateSpec fine = spec;
  fine.elements_x *= 2;
  fine.elements_y *= 2;
  std::pair<double, double> d_fine;
  std::vector<std::future<void>> jobs;
  jobs.push_back(std::async(std::launch::async, [&] {
    d_fine.first = no_gravity_e(fine) - e_no_gravity;
    d_fine.second = gravity ? -(log_f(fine) - std::log(f1)) / log_slope * e_best : d_fine.first;
  }));
  for (size_t i = 0; i < inputs.size(); ++i) {
    if (!(inputs[i].std > 0)) continue;
    jobs.push_back(std::async(std::launch::async, [&, i] {
      ancf::PlateSpec a = spec, b = spec;
      perturb_spec(&a, inputs[i].name, inputs[i].std);
      perturb_spec(&b, inputs[i].name, -inputs[i].std);
      d[i].first = 0.5 * (no_gravity_e(a) - no_gravity_e(b));
      d[i].second = gravity ? -0.5 * (log_f(a) - log_f(b)) / log_slope * e_best : d[i].first;
    }));
    if (jobs.size() >= std::max(1u, std::thread::hardware_concurrency())) {
      for (auto& j : jobs) j.get();
      jobs.clear();
    }
  }
  for (auto& j : jobs) j.get();
  const std::string mesh = std::to_string(spec.elements_x) + " x " + std::to_string(spec.elements_y);
  const std::string fine_mesh = std::to_string(fine.elements_x) + " x " + std::to_string(fine.elements_y);
  for (ModulusEstimate& e : *out) {
    UncertaintyComponent c;
    c.name = "discretisation";
    c.kind = "model";
    c.description = "the ANCF plate on " + fine_mesh + " elements instead of " + mesh + ": the shift of E" +
                    (e.method == "ancf_plate_no_gravity" ? "" : " (to first order in ln f1)");
    c.std = Eigen::VectorXd::Constant(1, e.method == "ancf_plate_no_gravity" ? d_fine.first : d_fine.second);
    e.budget.components.push_back(c);
  }
  for (size_t i = 0; i < inputs.size(); ++i)
    for (ModulusEstimate& e : *out) {
      const double v = e.method == "ancf_plate_no_gravity" ? d[i].first : d[i].second;
      e.budget.components.push_back(
          input_component(inputs[i], Eigen::VectorXd::Constant(1, v), "the experiment's " + inputs[i].name));
    }
}

double rss_of_inputs(const UncertaintyBudget& b) {
  double s = 0;
  for (const UncertaintyComponent& c : b.components)
    if (c.kind == "B" && c.name != "frame_rate") s += c.std[0] * c.std[0];
  return std::sqrt(s);
}

}  // namespace

std::vector<ModulusEstimate> youngs_modulus_estimates(const ancf::AnyExperiment& experiment, double f1,
                                                      double f1_std, const SpecTolerances& tolerances) {
  return youngs_modulus_estimates(experiment, f1, frequency_budget(f1_std), tolerances);
}

std::vector<ModulusEstimate> youngs_modulus_estimates(const ancf::AnyExperiment& experiment, double f1,
                                                      const UncertaintyBudget& f1_budget, const SpecTolerances& tolerances) {
  if (const auto* beam = std::get_if<ancf::BeamExperiment>(&experiment))
    return youngs_modulus_estimates(beam->structure, f1, f1_budget, tolerances);
  const auto& plate = std::get<ancf::PlateExperiment>(experiment);
  const int i = f1_budget.index("f_hz");
  const double f1_std = i >= 0 ? f1_budget.total()[i] : 0.0;
  std::vector<ModulusEstimate> out =
      ancf_modulus_estimates<ancf::PlateModel>(plate.structure, f1, f1_std, plate.simulation.statics, true);
  // dE/df from the estimate's frequency part: each of f1's components carried through it.
  for (ModulusEstimate& e : out) {
    e.budget.parameters = {"youngs_modulus_pa"};
    const double dE_df = f1_std > 0 ? e.std_from_frequency_pa / f1_std : 0.0;
    for (const UncertaintyComponent& fc : f1_budget.components) {
      UncertaintyComponent c = fc;
      c.std = Eigen::VectorXd::Constant(1, dE_df * fc.std[i]);
      e.budget.components.push_back(c);
    }
    if (i >= 0 && f1_budget.white_noise_std.size() > i)
      e.budget.white_noise_std = Eigen::VectorXd::Constant(1, dE_df * f1_budget.white_noise_std[i]);
    e.budget.not_included = {"the amplitude's shift of f1 (the plate's model is not released here)"};
  }
  add_plate_model_components(plate, f1, tolerances, &out);
  for (ModulusEstimate& e : out) {
    e.std_from_geometry_pa = rss_of_inputs(e.budget);
    e.std_pa = e.budget.total()[0];
  }
  return out;
}

}  // namespace flexid::identify
