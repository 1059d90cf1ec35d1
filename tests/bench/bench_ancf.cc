// Benchmarks of the ANCF beam: the paper's case as a whole run, and one element's forces + Jacobian.
#include <benchmark/benchmark.h>

#include <cmath>

#include <Eigen/LU>

#include "flexid/ancf/experiments.h"
#include "flexid/ancf/simulate.h"

namespace {

using namespace flexid::ancf;

BeamExperiment paper_case() {
  BeamExperiment ex;
  ex.structure.length_m = 0.4;
  ex.structure.section = CrossSection::circle(1e-3);
  ex.structure.density_kg_m3 = 7850;
  ex.structure.youngs_modulus_pa = 2e11;
  ex.structure.elements = 8;
  ex.structure.tip_body = TipBodySpec{0.020, {0, 0}, 0.0};
  ex.simulation.duration_s = 10.0;
  ex.simulation.integrator.step_s = 1e-3;
  return ex;
}

// The paper's beam (L = 0.4 m, d = 1 mm, 20 g tip mass) released straight: 10 s at 1 ms on
// `elements` elements, with the integrator's counts.
void run_paper_case(benchmark::State& state, int elements) {
  BeamExperiment ex = paper_case();
  ex.structure.elements = elements;
  IntegratorSummary summary;
  for (auto _ : state) {
    auto path = simulate_marker(ex, &summary);
    benchmark::DoNotOptimize(path.position_m.back());
  }
  state.counters["newton_per_step"] = static_cast<double>(summary.newton_iterations) / summary.steps;
  state.counters["factorizations"] = static_cast<double>(summary.factorizations);
  state.counters["split_steps"] = static_cast<double>(summary.substepped_steps);
}

void BM_PaperCaseRelease10s(benchmark::State& state) { run_paper_case(state, 8); }
BENCHMARK(BM_PaperCaseRelease10s)->Unit(benchmark::kMillisecond);

// The same 10 s on N elements: how the cost grows with the mesh (the banded matrices: ~N per step).
void BM_PaperCaseElements(benchmark::State& state) { run_paper_case(state, static_cast<int>(state.range(0))); }
BENCHMARK(BM_PaperCaseElements)->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond);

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

// The iteration matrix M + c_v D + c_q K of the paper case at its static sag (1 ms step).
BandedMatrix sag_iteration_matrix(const CantileverModel& model) {
  const Eigen::VectorXd q = solve_static<CantileverModel, double>(model, model.nominal_parameters(),
                                                                  Eigen::Vector2d::Zero(), model.reference_configuration());
  BandedMatrix S = model.make_matrix();
  model.iteration_matrix(q, 1.0, 5.3e-4, 2.6e-7, model.nominal_parameters(), 1.0, &S);
  return S;
}

// Forming the iteration matrix (8 element Jacobians, assembly, tip body).
void BM_IterationMatrix8(benchmark::State& state) {
  const CantileverModel model(paper_case().structure);
  const Eigen::VectorXd q = model.reference_configuration();
  BandedMatrix S = model.make_matrix();
  for (auto _ : state) {
    model.iteration_matrix(q, 1.0, 5.3e-4, 2.6e-7, model.nominal_parameters(), 1.0, &S);
    benchmark::DoNotOptimize(S(3, 3));
  }
}
BENCHMARK(BM_IterationMatrix8)->Unit(benchmark::kNanosecond);

// Factorisation of the 32 x 32 iteration matrix: banded (Cholesky, what the integrator uses) and dense.
void BM_FactorBanded32(benchmark::State& state) {
  const CantileverModel model(paper_case().structure);
  const BandedMatrix S = sag_iteration_matrix(model);
  BandedLU lu;
  for (auto _ : state) benchmark::DoNotOptimize(lu.factorize(S));
}
BENCHMARK(BM_FactorBanded32)->Unit(benchmark::kNanosecond);

void BM_FactorDense32(benchmark::State& state) {
  const CantileverModel model(paper_case().structure);
  const Eigen::MatrixXd S = sag_iteration_matrix(model).to_dense();
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(S.rows());
  for (auto _ : state) {
    lu.compute(S);
    benchmark::DoNotOptimize(lu.matrixLU()(3, 3));
  }
}
BENCHMARK(BM_FactorDense32)->Unit(benchmark::kNanosecond);

void BM_ResidualEvaluation8(benchmark::State& state) {
  const CantileverModel model(paper_case().structure);
  const Eigen::VectorXd q = model.reference_configuration(), v = Eigen::VectorXd::Constant(q.size(), 0.1);
  Eigen::VectorXd r;
  for (auto _ : state) {
    model.residual<double>(q, v, v, model.nominal_parameters(), &r);
    benchmark::DoNotOptimize(r[3]);
  }
}
BENCHMARK(BM_ResidualEvaluation8)->Unit(benchmark::kNanosecond);

}  // namespace

BENCHMARK_MAIN();
