// Benchmarks of the ANCF beam: the paper's case as a whole run, and one element's forces + Jacobian.
#include <benchmark/benchmark.h>

#include <cmath>

#include "flexid/ancf/experiment.h"

namespace {

using namespace flexid::ancf;

CantileverExperiment paper_case() {
  CantileverExperiment ex;
  ex.beam.length_m = 0.4;
  ex.beam.section = CrossSection::circle(1e-3);
  ex.beam.density_kg_m3 = 7850;
  ex.beam.youngs_modulus_pa = 2e11;
  ex.beam.elements = 8;
  ex.beam.tip_body = TipBodySpec{0.020, {0, 0}, 0.0};
  ex.simulation.duration_s = 10.0;
  ex.simulation.integrator.step_s = 1e-3;
  return ex;
}

// The paper's beam (L = 0.4 m, d = 1 mm, 20 g tip mass) released straight: 10 s at 1 ms, 8 elements.
void BM_PaperCaseRelease10s(benchmark::State& state) {
  const CantileverExperiment ex = paper_case();
  IntegratorSummary summary;
  for (auto _ : state) {
    auto path = simulate_marker(ex, &summary);
    benchmark::DoNotOptimize(path.position_m.back());
  }
  state.counters["newton_per_step"] = static_cast<double>(summary.newton_iterations) / summary.steps;
  state.counters["factorizations"] = static_cast<double>(summary.factorizations);
}
BENCHMARK(BM_PaperCaseRelease10s)->Unit(benchmark::kMillisecond);

void BM_ElementForcesAndJacobian(benchmark::State& state) {
  const double d = 1e-3, E = 2e11, A = M_PI * d * d / 4, I = M_PI * std::pow(d, 4) / 64;
  const BeamElement el(0.05, E * A, E * I, 7850 * A);
  Vector8<double> e;
  e << 0, 0, 1, 0, 0.049, 0.005, 0.98, 0.2;
  Vector8<double> Q;
  Matrix8<double> K;
  for (auto _ : state) {
    el.elastic_forces(e, &Q, &K);
    benchmark::DoNotOptimize(K(3, 3));
  }
}
BENCHMARK(BM_ElementForcesAndJacobian)->Unit(benchmark::kNanosecond);

}  // namespace

BENCHMARK_MAIN();
