// Benchmarks of the ANCF plate: the paper's plate as a whole run, one element's forces (+ Jacobian),
// one iteration matrix and its factorisation.
#include <benchmark/benchmark.h>

#include <cmath>

#include <Eigen/Cholesky>

#include "flexid/ancf/generalized_alpha.h"
#include "flexid/ancf/plate_model.h"
#include "flexid/ancf/statics.h"

namespace {

using namespace flexid::ancf;

PlateSpec paper_plate(int nx, int ny) {
  PlateSpec s;
  s.length_m = 0.4;
  s.width_m = 0.204;
  s.thickness_m = 0.4e-3;
  s.density_kg_m3 = 7850;
  s.material = PlateMaterial::isotropic(2e11, 0.3);
  s.elements_x = nx;
  s.elements_y = ny;
  s.tip_body = PlateTipBodySpec{0.4, 0.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero()};
  return s;
}

// The paper's plate (4 x 2 elements, 400 g, gravity) released from the equilibrium under a 1 N
// downward tip force: 10 s at a 1 ms step.
void BM_PaperPlateRelease10s(benchmark::State& state) {
  const PlateModel model(paper_plate(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))));
  const Parameters<double> p = model.nominal_parameters();
  PlateLoad load;
  load.force = model.point_force(0.0, Eigen::Vector3d(0.0, -1.0, 0.0));
  State<double> s0;
  s0.q = solve_static<PlateModel, double>(model, p, load, model.reference_configuration());
  s0.v = Eigen::VectorXd::Zero(model.num_dofs());
  IntegratorOptions opt;
  opt.step_s = 1e-3;
  opt.refactor_every_step = true;
  opt.tangent_reuse_steps = static_cast<int>(state.range(2));
  IntegratorSummary summary;
  for (auto _ : state) {
    GeneralizedAlpha<PlateModel, double> ga(model, p, opt);
    ga.initialize(s0);
    ga.run_until(10.0, nullptr);
    summary = ga.summary();
    benchmark::DoNotOptimize(ga.state().q[0]);
  }
  state.counters["newton_per_step"] = static_cast<double>(summary.newton_iterations) / summary.steps;
  state.counters["factorizations"] = static_cast<double>(summary.factorizations);
  state.counters["residuals_per_step"] = static_cast<double>(summary.residual_evaluations) / summary.steps;
}
BENCHMARK(BM_PaperPlateRelease10s)->Args({4, 2, 0})->Args({4, 2, 20})->Args({4, 2, 50})->Args({8, 4, 20})->Unit(benchmark::kMillisecond)->Iterations(1);

Vector48<double> bent_element(const PlateElement& el) {
  Vector48<double> e;
  for (int n = 0; n < 4; ++n) {
    const double p1 = (n & 1) * el.length(), p2 = (n >> 1) * el.width(), th = p1 / 0.5;
    e.segment<3>(12 * n) << 0.5 * std::sin(th), 0.5 * (1 - std::cos(th)), p2;
    e.segment<3>(12 * n + 3) << std::cos(th), std::sin(th), 0.01;
    e.segment<3>(12 * n + 6) << 0.0, 0.02, 1.0;
    e.segment<3>(12 * n + 9) << 0.0, 0.01, 0.0;
  }
  return e;
}

void BM_PlateElementForces(benchmark::State& state) {
  const PlateElement el(0.1, 0.102, 0.4e-3, 7850, PlateMaterial::isotropic(2e11, 0.3));
  const Vector48<double> e = bent_element(el);
  Vector48<double> Q;
  for (auto _ : state) {
    el.elastic_forces<double>(e, &Q, nullptr);
    benchmark::DoNotOptimize(Q[3]);
  }
}
BENCHMARK(BM_PlateElementForces)->Unit(benchmark::kMicrosecond);

void BM_PlateElementForcesAndJacobian(benchmark::State& state) {
  const PlateElement el(0.1, 0.102, 0.4e-3, 7850, PlateMaterial::isotropic(2e11, 0.3));
  const Vector48<double> e = bent_element(el);
  Vector48<double> Q;
  MatrixXT<double> K(48, 48);
  for (auto _ : state) {
    el.elastic_forces<double>(e, &Q, &K);
    benchmark::DoNotOptimize(K(3, 3));
  }
}
BENCHMARK(BM_PlateElementForcesAndJacobian)->Unit(benchmark::kMicrosecond);

void BM_PlateIterationMatrixAndFactorization(benchmark::State& state) {
  const PlateModel model(paper_plate(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))));
  const Eigen::VectorXd q = model.reference_configuration();
  PlateModel::Matrix S = model.make_matrix();
  PlateSolver solver;
  for (auto _ : state) {
    model.iteration_matrix(q, 1.0, 0.0, 2.5e-7, model.nominal_parameters(), 1.0, &S);
    benchmark::DoNotOptimize(solver.factorize(S));
  }
}
BENCHMARK(BM_PlateIterationMatrixAndFactorization)->Args({4, 2})->Args({8, 4})->Unit(benchmark::kMicrosecond);

// The same matrix factorised densely (Eigen LLT), for comparison with the sparse LDL^T.
void BM_PlateDenseFactorization(benchmark::State& state) {
  const PlateModel model(paper_plate(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))));
  PlateModel::Matrix S = model.make_matrix();
  model.iteration_matrix(model.reference_configuration(), 1.0, 0.0, 2.5e-7, model.nominal_parameters(), 1.0, &S);
  PlateSolver solver;
  Eigen::MatrixXd D(S);
  for (auto _ : state) {
    if (state.range(2)) {
      benchmark::DoNotOptimize(solver.factorize(S));
    } else {
      Eigen::LLT<Eigen::MatrixXd> llt(D);
      benchmark::DoNotOptimize(llt.info());
    }
  }
}
BENCHMARK(BM_PlateDenseFactorization)->Args({4, 2, 0})->Args({4, 2, 1})->Args({8, 4, 0})->Args({8, 4, 1})->Unit(benchmark::kMicrosecond);

void BM_PlateResidual(benchmark::State& state) {
  const PlateModel model(paper_plate(4, 2));
  const Eigen::VectorXd q = model.reference_configuration(), z = Eigen::VectorXd::Zero(model.num_dofs());
  Eigen::VectorXd r;
  for (auto _ : state) {
    model.residual<double>(q, z, z, model.nominal_parameters(), &r);
    benchmark::DoNotOptimize(r[0]);
  }
}
BENCHMARK(BM_PlateResidual)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
