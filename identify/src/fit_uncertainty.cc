// Stage 5 of the fit: the uncertainty budget at the solution (uncertainty.h). Every component is a
// parameter shift: the least squares linearised at the solution moves the unknowns by
//   du = -(J^T J)^-1 J^T dr
// when the residuals move by dr, so an input p with tolerance s_p contributes -(J^T J)^-1 J^T
// (dr/dp) s_p (the implicit-function theorem on the normal equations), the refined mesh its
// residuals' change, and the statistical part is the robust (Newey-West) covariance.
// dr/dp s_p is the central difference over +-1 standard uncertainty (the GUM's numerical
// sensitivity, 5.1.3 note 2): exact for a linear model, the secant over +-1 sigma otherwise.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <thread>

#include <Eigen/Cholesky>

#include "fit_stages.h"
#include "flexid/identify/finer_mesh.h"
#include "flexid/identify/robust_covariance.h"
#include "flexid/identify/tolerances.h"

namespace flexid::identify::detail {

namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The mesh twice as fine, and its description.
void refine(ancf::CantileverSpec* s) { s->elements *= 2; }
void refine(ancf::PlateSpec* s) {
  s->elements_x *= 2;
  s->elements_y *= 2;
}
std::string mesh_of(const ancf::CantileverSpec& s) { return std::to_string(s.elements) + " elements"; }
std::string mesh_of(const ancf::PlateSpec& s) {
  return std::to_string(s.elements_x) + " x " + std::to_string(s.elements_y) + " elements";
}

// The linearised least squares at the solution, in SI columns.
class Linearised {
 public:
  Linearised(const RowMajor& J, const Eigen::VectorXd& unit) : Jsi_(J * unit.cwiseInverse().asDiagonal()) {
    ldlt_.compute(Jsi_.transpose() * Jsi_);
  }
  bool ok() const { return ldlt_.info() == Eigen::Success && ldlt_.vectorD().minCoeff() > 0; }
  const Eigen::MatrixXd& J() const { return Jsi_; }
  /// The unknowns' shift (SI) for a shift dr of the residuals.
  Eigen::VectorXd shift(const Eigen::VectorXd& dr) const { return -ldlt_.solve(Jsi_.transpose() * dr); }

 private:
  Eigen::MatrixXd Jsi_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
};

// The measured coordinates' shift (in the residuals' unit) for a world-frame input.
Eigen::VectorXd measurement_shift(const std::string& name, double s, const FitModel& model) {
  const MeasuredPath& track = model.track();
  const int d = model.dimensions();
  Eigen::VectorXd dr(model.num_residuals());
  for (size_t f = 0; f < track.size(); ++f) {
    const Eigen::Vector3d m = model.observation().measured(track, f);
    Eigen::Vector3d dm = Eigen::Vector3d::Zero();
    if (name == "scale") dm = s * m;
    if (name == "angle_rad") dm = s * Eigen::Vector3d(-m.y(), m.x(), 0.0);
    for (int a = 0; a < 3; ++a)
      if (name == std::string("origin_") + "xyz"[a] + "_m") dm[a] = s;
    for (int i = 0; i < d; ++i) dr[d * static_cast<Eigen::Index>(f) + i] = -dm[i];  // r = prediction - measured
  }
  return dr;
}

struct BudgetContext {
  FitModel& model;
  const std::vector<double>& x;  ///< the solution, internal units
  const Eigen::VectorXd& unit;   ///< SI = x * unit
  const Linearised& lin;
  const Eigen::VectorXd& r;
};

// f(i) for i = 0 .. n-1 on the machine's cores.
template <class F>
void parallel_for(size_t n, F&& f) {
  std::atomic<size_t> next{0};
  const size_t threads = std::min<size_t>(n, std::max(1u, std::thread::hardware_concurrency()));
  auto work = [&] {
    struct Mark {  // the cores are taken: no derivative thread per simulation
      bool was = in_parallel_work();
      explicit Mark(bool on) { in_parallel_work() = on; }
      ~Mark() { in_parallel_work() = was; }
    } mark(threads > 1);
    for (size_t i = next++; i < n; i = next++) f(i);
  };
  std::vector<std::thread> pool;
  for (size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
}

// The residuals at x of each experiment (same track, options, layout and observation), run on
// the machine's cores; a failed simulation leaves its entry empty and its message in *errors.
template <class Model>
std::vector<Eigen::VectorXd> residuals_of(const std::vector<ancf::Experiment<Model>>& experiments,
                                          const FitOptions& o, const BudgetContext& c,
                                          std::vector<std::string>* errors) {
  const size_t n = experiments.size();
  std::vector<Eigen::VectorXd> out(n);
  errors->assign(n, "");
  parallel_for(n, [&](size_t i) {
    try {
      Eigen::VectorXd r(c.r.size());
      make_fit_model(experiments[i], c.model.track(), o, c.model.layout(), c.model.observation())
          ->evaluate(c.x.data(), r.data(), nullptr, true);
      out[i] = std::move(r);
    } catch (const std::exception& e) {
      (*errors)[i] = e.what();
    }
  });
  return out;
}

// f(key, index, |shift|, statistical std) for E and alpha where the model component d moves the
// estimate by more than its statistical standard error (the first component).
template <class F>
void for_each_above_statistical(const UncertaintyBudget& b, const UncertaintyComponent& d, F&& f) {
  const UncertaintyComponent& stat = b.components.front();
  for (const char* key : {"youngs_modulus_pa", "alpha_per_s"}) {
    const int p = b.index(key);
    if (p >= 0 && std::abs(d.std[p]) > stat.std[p]) f(key, p, std::abs(d.std[p]), stat.std[p]);
  }
}

template <class Model>
void warn_discretisation(const ancf::Experiment<Model>& ex, const UncertaintyBudget& b, const UncertaintyComponent& d,
                         std::vector<Warning>* warnings) {
  for_each_above_statistical(b, d, [&](const char* key, int, double v, double stat) {
    const double ratio = v * 4.0 / 3.0 / stat;  // the coarse mesh's error ~ 4/3 the shift
    warnings->push_back({"discretisation", Severity::kWarning,
                         std::string("the mesh's discretisation moves ") + key + " more than its statistical "
                             "uncertainty (" + format_number(v) + " vs " + format_number(stat) + "); a mesh of about " +
                             finer_mesh(ex.structure, std::max(ratio, 4.0)) + " would make it smaller",
                         key});
  });
}

// The shift of the optimum to half the step (the fit's fixed steps).
template <class Model>
void add_time_step_component(const ancf::Experiment<Model>& ex, const BudgetContext& c, const Eigen::VectorXd& r,
                             const std::string& error, UncertaintyBudget* b) {
  const double h = ex.simulation.integrator.step_s;
  if (!error.empty()) {
    b->not_included.push_back("the time step: the run at half the step failed (" + error + ")");
    return;
  }
  UncertaintyComponent d;
  d.name = "time_step";
  d.kind = "model";
  d.description = "the shift of the optimum from simulation.step_s = " + format_number(h) + " s to half of it";
  d.std = c.lin.shift(r - c.r);
  b->components.push_back(d);
}

// Once the budget is complete: a warning when the time step moves E or alpha by more than the
// statistical part and carries at least a tenth of the total variance, with the step that would
// bring it to a third of the total (or the statistical part, whichever is larger; the method's
// error ~ h^2, the coarse step's ~ 4/3 of the shift to half of it).
void warn_time_step(double step_s, const UncertaintyBudget& b, std::vector<Warning>* warnings) {
  const UncertaintyComponent* d = b.find("time_step");
  if (!d) return;
  const Eigen::VectorXd total = b.total();
  for_each_above_statistical(b, *d, [&](const char* key, int p, double v, double stat) {
    if (!(v * v >= 0.1 * total[p] * total[p])) return;
    const double ratio = std::max(v * 4.0 / 3.0 / std::max(stat, total[p] / 3.0), 1.0);
    warnings->push_back({"time_step", Severity::kWarning,
                         std::string("the simulation's time step moves ") + key + " by " + format_number(v) +
                             ", more than its statistical uncertainty (" + format_number(stat) + ") and " +
                             format_number(100 * v * v / (total[p] * total[p])) +
                             " % of its budget's variance; simulation.step_s = " +
                             format_number(step_s / std::sqrt(ratio)) + " s would make it smaller",
                         key});
  });
}

// A structure input's two sides (+-1 standard uncertainty): the experiments and the linearised
// shifts of the optimum (SI), which refit_structure_inputs() replaces by refits.
template <class Model>
struct StructureInput {
  size_t component;  ///< its index in the budget
  ancf::Experiment<Model> side[2];
  Eigen::VectorXd shift[2];
};

// The refined mesh (one simulation) and every structure input with a tolerance (two: the central
// difference over +-1 standard uncertainty), in parallel, linearised; the inputs' sides into
// *inputs_out for the refits. A one-sided increment (Kragten's) was tried: at a 0.5 % length
// tolerance its second-order term, projected on alpha, made alpha's sensitivity to the length 2.5
// times that of whole refits (the central one: within 12 %).
template <class Model>
void add_simulated_components(const ancf::Experiment<Model>& ex, const FitOptions& o, const BudgetContext& c,
                              UncertaintyBudget* b, std::vector<Warning>* warnings,
                              std::vector<StructureInput<Model>>* inputs_out) {
  std::vector<ancf::Experiment<Model>> runs;
  std::vector<InputTolerance> inputs;
  if (o.uncertainty.refine_mesh) {
    runs.push_back(ex);
    refine(&runs.back().structure);
  }
  if (o.uncertainty.refine_step) {
    runs.push_back(ex);
    runs.back().simulation.integrator.step_s *= 0.5;
  }
  for (const InputTolerance& t : spec_input_tolerances(ex.structure, o.uncertainty.tolerances)) {
    if (!(t.std > 0) || (t.name == "tip_mass_kg" && o.fit_tip_mass)) continue;
    if (!o.uncertainty.structure_inputs) {
      b->not_included.push_back(t.name + " (the structure's inputs were not simulated)");
      continue;
    }
    for (int sign : {1, -1}) {
      runs.push_back(ex);
      perturb_spec(&runs.back().structure, t.name, sign * t.std);
    }
    inputs.push_back(t);
  }
  if (!o.uncertainty.refine_mesh) b->not_included.push_back("the discretisation (the mesh was not refined)");
  if (!o.uncertainty.refine_step) b->not_included.push_back("the time step (the step was not refined)");
  std::vector<std::string> errors;
  const std::vector<Eigen::VectorXd> r = residuals_of(runs, o, c, &errors);
  size_t k = 0;
  if (o.uncertainty.refine_mesh) {
    if (errors[0].empty()) {
      UncertaintyComponent d;
      d.name = "discretisation";
      d.kind = "model";
      d.description =
          "the shift of the optimum from the " + mesh_of(ex.structure) + " mesh to " + mesh_of(runs[0].structure);
      d.std = c.lin.shift(r[0] - c.r);
      b->components.push_back(d);
      warn_discretisation(ex, *b, d, warnings);
    } else {
      b->not_included.push_back("the discretisation: the " + mesh_of(runs[0].structure) + " mesh failed (" +
                                errors[0] + ")");
    }
    k = 1;
  }
  if (o.uncertainty.refine_step) {
    add_time_step_component(ex, c, r[k], errors[k], b);
    ++k;
  }
  for (size_t i = 0; i < inputs.size(); ++i, k += 2) {
    const std::string& failed = errors[k].empty() ? errors[k + 1] : errors[k];
    if (!failed.empty()) {
      b->not_included.push_back(inputs[i].name + ": the simulation failed at its tolerance (" + failed + ")");
      continue;
    }
    StructureInput<Model> in{b->components.size(), {runs[k], runs[k + 1]},
                             {c.lin.shift(r[k] - c.r), c.lin.shift(r[k + 1] - c.r)}};
    b->components.push_back(input_component(inputs[i], 0.5 * (in.shift[0] - in.shift[1]),
                                            "the experiment's " + inputs[i].name + ", linearised"));
    inputs_out->push_back(std::move(in));
  }
}

// The least squares of experiment e on `track` from *x (internal units) until the Gauss-Newton step
// left is below `tolerance` (SI); adds its simulations to *simulations. True when it stopped so.
template <class Model>
bool refit_from(const ancf::Experiment<Model>& e, const MeasuredPath& track, const FitOptions& o,
                const BudgetContext& c, const Eigen::VectorXd& tolerance, std::vector<double>* x, int* simulations) {
  std::unique_ptr<FitModel> model = make_fit_model(e, track, o, c.model.layout(), c.model.observation());
  LeastSquares solver(*model, o, x);
  const bool ok = solver.solve_until_step_below(tolerance.cwiseQuotient(c.unit), o.uncertainty.refit_max_iterations);
  *simulations += model->jet_simulations + model->double_simulations;
  return ok;
}

// The optimum of the experiment e, refitted from the solution moved by `shift` (SI) until the
// Gauss-Newton step left is below `tolerance` (SI): its shift from the solution (SI) and the
// simulations it took. A track longer than the fit's continuation allows in one stage is refitted
// on the same windows first (the first continuation_window_s, then twice as long...): over many
// periods the linearised start can be off by tens of degrees of phase, from where the whole track's
// least squares creeps (the 60 s track of BM_LongTrackFit: three sides stopped after 10 iterations).
// Throws what the fit throws.
template <class Model>
Eigen::VectorXd refitted_shift(const ancf::Experiment<Model>& e, const FitOptions& o, const BudgetContext& c,
                               const Eigen::VectorXd& shift, const Eigen::VectorXd& tolerance, bool* converged,
                               int* simulations) {
  std::vector<double> x = c.x;
  Eigen::VectorXd lower, upper;
  unknown_bounds(c.model.layout(), o, &lower, &upper);
  for (size_t i = 0; i < x.size(); ++i) {  // the linearised start, within the unknown's bounds
    const double moved = c.x[i] + shift[i] / c.unit[i];
    if (moved >= lower[i] && moved <= upper[i]) x[i] = moved;
  }
  const MeasuredPath& track = c.model.track();
  *simulations = 0;
  for (double w : continuation_windows(track, o.continuation_window_s))
    refit_from(e, samples_until(track, track.t_s.front() + w), o, c, tolerance, &x, simulations);
  *converged = refit_from(e, track, o, c, tolerance, &x, simulations);
  Eigen::VectorXd out(x.size());
  for (Eigen::Index i = 0; i < out.size(); ++i) out[i] = (x[i] - c.x[i]) * c.unit[i];
  return out;
}

// Below this fraction of every unknown's total std, an input keeps its linearised component: were
// a refit to double it, the total would grow by under 2 %.
constexpr double kRefitShare = 0.1;

// One side's refit: its shift of the optimum (SI), or the error that stopped it.
struct Refit {
  Eigen::VectorXd shift;
  std::string error;
  int simulations = 0;
  bool converged = false;
};

// The refits of both sides of the inputs `which` (in parallel), to `tolerance` (SI).
template <class Model>
std::vector<Refit> refit_sides(const FitOptions& o, const BudgetContext& c, const std::vector<StructureInput<Model>>& in,
                               const std::vector<size_t>& which, const Eigen::VectorXd& tolerance) {
  std::vector<Refit> out(2 * which.size());
  parallel_for(out.size(), [&](size_t k) {
    const StructureInput<Model>& s = in[which[k / 2]];
    try {
      out[k].shift = refitted_shift(s.side[k % 2], o, c, s.shift[k % 2], tolerance, &out[k].converged,
                                    &out[k].simulations);
    } catch (const std::exception& e) {
      out[k].error = e.what();
    }
  });
  return out;
}

// Each structure input's component as the half difference of its two sides' refits, stopped at
// refit_tolerance of the budget's linearised total. On a large release with the model off the data
// the linearised shift can be far from the refit's (the least squares' curvature then has a large
// part from the residuals, which the linearisation J^T J leaves out). A side whose refit fails keeps
// the linearised component and says so; so does an input with a small share (kRefitShare).
template <class Model>
void refit_structure_inputs(const FitOptions& o, const BudgetContext& c, const std::vector<StructureInput<Model>>& in,
                            UncertaintyBudget* b, std::vector<Warning>* warnings) {
  if (!(o.uncertainty.refit_tolerance > 0) || in.empty()) return;
  const Eigen::VectorXd total = b->total();
  std::vector<size_t> which;
  for (size_t i = 0; i < in.size(); ++i)
    if ((b->components[in[i].component].std.cwiseAbs().array() >= kRefitShare * total.array()).any())
      which.push_back(i);
  const Eigen::VectorXd tolerance =
      (o.uncertainty.refit_tolerance * total).cwiseMax(Eigen::VectorXd::Constant(total.size(), 1e-300));
  const std::vector<Refit> r = refit_sides(o, c, in, which, tolerance);
  for (size_t k = 0; k < which.size(); ++k) {
    UncertaintyComponent& d = b->components[in[which[k]].component];
    const Refit &plus = r[2 * k], &minus = r[2 * k + 1];
    const std::string what = "the experiment's " + d.name;
    if (!plus.error.empty() || !minus.error.empty()) {
      d.description = what + ", linearised (its refit failed: " + (plus.error.empty() ? minus.error : plus.error) + ")";
      continue;
    }
    d.std = 0.5 * (plus.shift - minus.shift);
    const bool converged = plus.converged && minus.converged;
    const std::string stopped =
        "stopped after " + std::to_string(o.uncertainty.refit_max_iterations) + " iterations before its tolerance";
    d.description = what + ", refitted at +-1 standard uncertainty (" +
                    std::to_string(plus.simulations + minus.simulations) + " simulations" +
                    (converged ? ")" : "; " + stopped + ")");
    if (!converged)
      warnings->push_back({"refit_not_converged", Severity::kWarning,
                           "the budget's refit of " + d.name + " " + stopped +
                               " (fit.refit_tolerance): its component, and the totals, may be off",
                           d.name});
  }
}

// The observation's own inputs (a camera's intrinsics and pose): the fitted path seen through the
// observation with the input at +-1 standard uncertainty, no simulation beyond the one at the solution.
void add_observation_components(const FitOptions& o, const BudgetContext& c, UncertaintyBudget* b) {
  const Observation& obs = c.model.observation();
  const std::vector<InputTolerance> inputs = obs.inputs(o.uncertainty.tolerances);
  if (std::none_of(inputs.begin(), inputs.end(), [](const InputTolerance& t) { return t.std > 0; })) return;
  std::vector<Eigen::Vector3d> world, predicted;
  c.model.fitted(c.x.data(), &world, &predicted);
  const int d = c.model.dimensions();
  const double unit = obs.metres_per_unit();
  for (const InputTolerance& t : inputs) {
    if (!(t.std > 0)) continue;
    Eigen::VectorXd dr(c.r.size());
    for (size_t f = 0; f < world.size(); ++f) {
      const Eigen::Vector3d moved =
          0.5 * (obs.predict_moved(world[f], t.name, t.std) - obs.predict_moved(world[f], t.name, -t.std));
      for (int i = 0; i < d; ++i) dr[d * static_cast<Eigen::Index>(f) + i] = unit * moved[i];
    }
    b->components.push_back(input_component(t, c.lin.shift(dr), "the camera's " + t.name));
  }
}

// The measurement's inputs: their residual shifts are known without a simulation.
void add_measurement_components(const FitOptions& o, const BudgetContext& c, UncertaintyBudget* b) {
  const bool world = c.model.observation().name() == "world";
  for (const InputTolerance& t : measurement_input_tolerances(o.uncertainty.tolerances, c.model.dimensions(), world)) {
    if (!(t.std > 0)) continue;
    Eigen::VectorXd dr;
    if (t.name == "frame_rate") {
      // Frame k's true time is t_k (1 + s): the residuals move by their rate times t_k s.
      const std::vector<double> rate = c.model.residual_rates(c.x.data());
      dr.resize(c.r.size());
      const int d = c.model.dimensions();
      for (Eigen::Index i = 0; i < dr.size(); ++i) dr[i] = rate[i] * c.model.track().t_s[i / d] * t.std;
    } else {
      dr = measurement_shift(t.name, t.std, c.model);
    }
    b->components.push_back(input_component(t, c.lin.shift(dr), "the measurement's " + t.name));
  }
  add_observation_components(o, c, b);
}

// The statistical component and the white-noise standard errors.
bool add_statistical(const FitOptions& o, const BudgetContext& c, const FitSummary& s, UncertaintyBudget* b) {
  RobustCovariance rc;
  try {
    rc = newey_west_covariance(c.lin.J(), c.r, c.model.dimensions(), o.uncertainty.bandwidth, Prewhitening::kResidualAr1);
  } catch (const std::invalid_argument&) {
    return false;
  }
  UncertaintyComponent st;
  st.name = "statistical";
  st.kind = "A";
  std::ostringstream d;
  d << "the residuals' scatter, robust to their autocorrelation (their AR(1) part, rho " << std::fixed
    << std::setprecision(2) << rc.residual_ar1 << ", moved into the Jacobian; then Newey-West, " << rc.bandwidth
    << " samples)";
  st.description = d.str();
  st.std = rc.covariance.diagonal().cwiseSqrt();
  b->components.push_back(st);
  b->statistical_covariance = rc.covariance;
  b->bandwidth = rc.bandwidth;
  b->white_noise_std = s.covariance.diagonal().cwiseSqrt();
  return true;
}

// The totals in place of the statistical standard errors.
void apply_totals(const UncertaintyBudget& b, FitSummary* s) {
  s->covariance = b.covariance();
  const Eigen::VectorXd total = b.total();
  for (size_t i = 0; i < s->parameters.size(); ++i) s->parameters[i].std = total[static_cast<Eigen::Index>(i)];
  const int e = b.index("youngs_modulus_pa"), a = b.index("alpha_per_s");
  s->youngs_modulus_std_pa = total[e];
  s->alpha_std_per_s = total[a];
  s->correlation_e_alpha = s->covariance(e, a) / std::sqrt(s->covariance(e, e) * s->covariance(a, a));
}

}  // namespace

template <class Model>
void add_uncertainty_budget(const ancf::Experiment<Model>& ex, const FitOptions& o, FitModel& model,
                            const std::vector<double>& x, const Eigen::VectorXd& unit, FitSummary* s) {
  if (!o.uncertainty.enabled || !(s->covariance.allFinite())) return;
  const int m = model.num_residuals(), n = model.layout().n;
  Eigen::VectorXd r(m);
  RowMajor J(m, n);
  model.evaluate(x.data(), r.data(), J.data());
  const Linearised lin(J, unit);
  if (!lin.ok()) return;
  UncertaintyBudget b;
  for (const FitParameter& p : s->parameters) b.parameters.push_back(p.name);
  const BudgetContext c{model, x, unit, lin, r};
  if (!add_statistical(o, c, *s, &b)) return;
  std::vector<StructureInput<Model>> inputs;
  add_simulated_components(ex, o, c, &b, &s->warnings, &inputs);
  add_measurement_components(o, c, &b);
  refit_structure_inputs(o, c, inputs, &b, &s->warnings);
  warn_time_step(ex.simulation.integrator.step_s, b, &s->warnings);
  apply_totals(b, s);
  s->uncertainty = std::move(b);
}

template void add_uncertainty_budget<ancf::CantileverModel>(const ancf::Experiment<ancf::CantileverModel>&,
                                                            const FitOptions&, FitModel&, const std::vector<double>&,
                                                            const Eigen::VectorXd&, FitSummary*);
template void add_uncertainty_budget<ancf::PlateModel>(const ancf::Experiment<ancf::PlateModel>&, const FitOptions&,
                                                       FitModel&, const std::vector<double>&, const Eigen::VectorXd&,
                                                       FitSummary*);

}  // namespace flexid::identify::detail
