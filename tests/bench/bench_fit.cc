// Benchmarks of the fit on the paper's case (L = 0.4 m, d = 1 mm, 20 g, released straight, 6 s of
// track at 250 fps, 8 elements, 1 ms steps): one simulation in double and in Jet (2 and 4
// derivatives; the fit's evaluation with its Jacobian), and the whole fit from 20 % off in E.
// The plate: one 3D fit of the paper's plate (400 x 204 x 0.4 mm, 400 g, gravity; 4 x 2 mesh, 2 ms
// steps, 3 s of track at 250 fps with x, y, z) from 15 % off in E. BM_LongTrackFit: 10, 20 and 60 s
// of track at 1000 fps; BM_LongReleaseSensitivityToE: how far the 60 s path moves for tiny changes
// of E.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <ceres/jet.h>

#include "../identify/fit_test_util.h"
#include "../identify/plate_test_util.h"
#include "flexid/identify/fit.h"

namespace {

using namespace flexid;

void BM_Simulation6sDouble(benchmark::State& state) {
  const ancf::BeamExperiment ex = identify::testing::paper_case(8, 6.0);
  const ancf::CantileverModel model(ex.structure);
  for (auto _ : state) {
    auto path = ancf::simulate_marker(model, ex, model.nominal_parameters());
    benchmark::DoNotOptimize(path.position_m.back());
  }
  state.counters["simulations_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Simulation6sDouble)->Unit(benchmark::kMillisecond);

// Residual evaluations (of them in Jets) and factorisations per step of the last run.
void per_step_counters(const ancf::IntegratorSummary& s, benchmark::State* state) {
  const double steps = static_cast<double>(s.steps);
  state->counters["residuals_per_step"] = static_cast<double>(s.residual_evaluations) / steps;
  state->counters["jet_residuals_per_step"] = static_cast<double>(s.jet_residual_evaluations) / steps;
  state->counters["factorizations_per_step"] = static_cast<double>(s.factorizations) / steps;
}

template <int N>
void BM_Simulation6sJet(benchmark::State& state) {
  using Jet = ceres::Jet<double, N>;
  ancf::BeamExperiment ex = identify::testing::paper_case(8, 6.0);
  ex.simulation.integrator.derivative_thread = state.range(0) == 1;  // argument 1: values on a second thread
  const ancf::CantileverModel model(ex.structure);
  ancf::Parameters<Jet> p;
  // Seeded with 1e-2 as the fit does (identify/src/fit.cc, kSeed): with unit seeds the derivative
  // parts (metres per unit E factor) can miss the integrator's absolute Newton tolerance.
  p.stiffness_factor = Jet(1.0);
  p.stiffness_factor.v[0] = 1e-2;
  p.alpha_per_s = Jet(0.02);
  p.alpha_per_s.v[1] = 1e-2;
  ancf::IntegratorSummary summary;
  for (auto _ : state) {
    auto path = ancf::simulate_marker(model, ex, p, &summary);
    benchmark::DoNotOptimize(path.position_m.back());
  }
  state.counters["simulations_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
  per_step_counters(summary, &state);
}
BENCHMARK_TEMPLATE(BM_Simulation6sJet, 2)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(BM_Simulation6sJet, 4)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The paper's plate as BM_PaperPlateFit3D's model simulates it: 4 x 2 elements, 3 s at 2 ms, double
// and Jet<2> (seeded like the fit; argument 1: the values from a double run on a second thread).
template <typename T>
void BM_PlateSimulation3s(benchmark::State& state) {
  ancf::PlateExperiment ex = identify::testing::paper_plate(4, 2, 2e-3);
  ex.simulation.duration_s = 3.0;
  ex.simulation.integrator.derivative_thread = state.range(0) == 1;
  const ancf::PlateModel model(ex.structure);
  ancf::Parameters<T> p;
  p.alpha_per_s = T(0.05);
  if constexpr (!ancf::kIsPlainScalar<T>) {
    p.stiffness_factor.v[0] = 1e-2;
    p.alpha_per_s.v[1] = 1e-2;
  }
  ancf::IntegratorSummary summary;
  for (auto _ : state) {
    auto path = ancf::simulate_marker(model, ex, p, &summary);
    benchmark::DoNotOptimize(path.position_m.back());
  }
  per_step_counters(summary, &state);
}
BENCHMARK_TEMPLATE(BM_PlateSimulation3s, double)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_PlateSimulation3s, ceres::Jet<double, 2>)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The budget's components, each with how it was had.
void print_budget(const identify::FitSummary& s) {
  for (const identify::UncertaintyComponent& c : s.uncertainty.components)
    std::fprintf(stderr, "  %-18s %s\n", c.name.c_str(), c.description.c_str());
}

// The whole fit (E and alpha; estimates, least squares, covariance), 0.1 mm noise, start E +20 %,
// alpha 0.
void BM_PaperCaseFit(benchmark::State& state) {
  const ancf::BeamExperiment truth = identify::testing::paper_case(8, 6.0);
  const identify::MeasuredPath track = identify::testing::synthetic_track(truth, 250, 6.0, 0.0, 1e-4, 2026);
  ancf::BeamExperiment start = truth;
  start.structure.youngs_modulus_pa *= 1.2;
  start.structure.damping.alpha_per_s = 0.0;
  identify::FitSummary s;
  identify::FitOptions o;
  if (state.range(0) == 0) o.uncertainty.refit_tolerance = 0.0;  // the structure inputs linearised
  for (auto _ : state) {
    s = identify::fit(start, track, o);
    benchmark::DoNotOptimize(s);  // the whole summary: DoNotOptimize of one double member ("+m,r"
                                  // with GCC) left garbage in it
  }
  std::fprintf(stderr, "paper-case fit: %s\n", s.brief_report().c_str());
  print_budget(s);
  state.counters["iterations"] = s.iterations;
  state.counters["double_sims"] = s.double_simulations;
  state.counters["jet_sims"] = s.jet_simulations;
  state.counters["converged"] = s.converged;
}
// Argument 1: the whole budget; 0: its structure inputs linearised (fit.refit_tolerance 0).
BENCHMARK(BM_PaperCaseFit)->Arg(1)->Arg(0)->Unit(benchmark::kSecond)->Iterations(1);

// The plate's fit (E and alpha from x, y, z; estimates, least squares, covariance), 0.1 mm noise,
// start E +15 %, alpha 0; truth alpha 0.05 /s.
void BM_PaperPlateFit3D(benchmark::State& state) {
  const ancf::PlateExperiment truth = identify::testing::paper_plate(4, 2, 2e-3);
  const identify::MeasuredPath track = identify::testing::synthetic_plate_track(truth, 250, 3.0, 1e-4, 2026);
  ancf::PlateExperiment start = truth;
  start.structure.material = ancf::PlateMaterial::isotropic(2.3e11, 0.3);
  start.structure.damping.alpha_per_s = 0.0;
  identify::FitSummary s;
  identify::FitOptions o;
  if (state.range(0) == 0) o.uncertainty.refit_tolerance = 0.0;
  for (auto _ : state) {
    s = identify::fit(start, track, o);
    benchmark::DoNotOptimize(s);
  }
  std::fprintf(stderr, "paper-plate 3D fit: %s\n  E error %+.4f %%, alpha error %+.3f %%\n", s.brief_report().c_str(),
               100.0 * (s.youngs_modulus_pa / 2e11 - 1.0), 100.0 * (s.alpha_per_s / 0.05 - 1.0));
  print_budget(s);
  state.counters["iterations"] = s.iterations;
  state.counters["double_sims"] = s.double_simulations;
  state.counters["jet_sims"] = s.jet_simulations;
  state.counters["converged"] = s.converged;
}
BENCHMARK(BM_PaperPlateFit3D)->Arg(1)->Arg(0)->Unit(benchmark::kSecond)->Iterations(1);

// A long record: the paper's beam at 1000 fps for `seconds` (60 s: 60 001 samples), the truth on 16
// elements (the fit's model has 8), 0.1 mm noise, start E +20 %, alpha 0; the whole fit with its
// uncertainty budget. The 60 s fit's E is printed beside the fit of the first 10 s of the same track.
void BM_LongTrackFit(benchmark::State& state) {
  const double seconds = static_cast<double>(state.range(0));
  static const identify::MeasuredPath whole =
      identify::testing::synthetic_track(identify::testing::paper_case(16, 60.0), 1000, 60.0, 0.0, 1e-4, 2026);
  identify::MeasuredPath track = whole;
  const size_t n = static_cast<size_t>(std::lround(seconds * 1000)) + 1;
  track.t_s.resize(n), track.x_m.resize(n), track.y_m.resize(n);
  ancf::BeamExperiment start = identify::testing::paper_case(8, seconds);
  start.structure.youngs_modulus_pa *= 1.2;
  start.structure.damping.alpha_per_s = 0.0;
  identify::FitSummary s;
  for (auto _ : state) {
    s = identify::fit(start, track);
    benchmark::DoNotOptimize(s);
  }
  std::fprintf(stderr, "%.0f s fit: E %.6e +- %.3e Pa (truth 2e11 on 16 elements), alpha %.5f +- %.5f 1/s (0.02)\n  %s\n",
               seconds, s.youngs_modulus_pa, s.youngs_modulus_std_pa, s.alpha_per_s, s.alpha_std_per_s,
               s.brief_report().c_str());
  print_budget(s);
  state.counters["samples"] = static_cast<double>(n);
  state.counters["iterations"] = s.iterations;
  state.counters["double_sims"] = s.double_simulations;
  state.counters["jet_sims"] = s.jet_simulations;
  state.counters["E_GPa"] = s.youngs_modulus_pa * 1e-9;
  state.counters["E_std_GPa"] = s.youngs_modulus_std_pa * 1e-9;
}
BENCHMARK(BM_LongTrackFit)->Arg(10)->Arg(20)->Arg(60)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// How the paper's large release (8 elements, 60 s at 1 ms, fixed steps) answers a change of E by
// 1e-9 and by 1e-7 relative, at Newton tolerance 1e-8 and 1e-11: the largest distance of the marker
// from the unperturbed run's over the 0.5 s before each time, and how many steps each run split
// because Newton failed on them. A path smooth in E moves 100 times as far for the larger change;
// printed to stderr.
void BM_LongReleaseSensitivityToE(benchmark::State& state) {
  for (auto _ : state) {
    for (double tol : {1e-8, 1e-11}) {
      ancf::BeamExperiment ex = identify::testing::paper_case(8, 60.0);
      ex.simulation.integrator.local_error_tolerance = std::numeric_limits<double>::infinity();
      ex.simulation.integrator.tolerance = tol;
      ancf::IntegratorSummary sa, sb, sc;
      const auto a = ancf::simulate_marker(ex, &sa);
      ex.structure.youngs_modulus_pa = 2e11 * (1 + 1e-9);
      const auto b = ancf::simulate_marker(ex, &sb);
      ex.structure.youngs_modulus_pa = 2e11 * (1 + 1e-7);
      const auto c = ancf::simulate_marker(ex, &sc);
      std::fprintf(stderr, "Newton tolerance %g: steps split where Newton failed %ld, %ld, %ld (E, +1e-9, +1e-7)\n", tol,
                   sa.substepped_steps, sb.substepped_steps, sc.substepped_steps);
      for (double t : {1.0, 5.0, 10.0, 15.0, 20.0, 30.0, 45.0, 60.0}) {
        const size_t end = static_cast<size_t>(std::lround(t / 1e-3)), begin = end - 500;
        double d9 = 0, d7 = 0;
        for (size_t k = begin; k <= end; ++k) {
          d9 = std::max(d9, (a.position_m[k] - b.position_m[k]).norm());
          d7 = std::max(d7, (a.position_m[k] - c.position_m[k]).norm());
        }
        std::fprintf(stderr, "  t %4.0f s: dE 1e-9 moves it %.2e m, dE 1e-7 %.2e m (ratio %.0f)\n", t, d9, d7, d7 / d9);
      }
    }
  }
}
BENCHMARK(BM_LongReleaseSensitivityToE)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
