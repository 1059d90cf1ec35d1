// The structure concept (ancf/structure.h) on both of its models, with one typed test per property:
// the initial shapes mean the same for the beam and the plate, the impact of `tip_velocity` strikes
// the resolved modes and barely the unresolved ones, the tip force directions are the transpose of
// the tip's velocity, the marker frame is orthonormal at the marker, the modes are M-orthonormal.
#include <cmath>
#include <cstdio>

#include <Eigen/Eigenvalues>
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "flexid/ancf/experiments.h"
#include "flexid/ancf/generalized_alpha.h"
#include "flexid/ancf/impact.h"
#include "flexid/ancf/modal.h"
#include "flexid/ancf/simulate.h"
#include "paper_case.h"

namespace flexid::ancf {
namespace {

// The paper's beam (8 elements, 20 g) and the paper's plate (2 x 1 elements, 400 g), both under
// gravity with Rayleigh alpha: short runs at 1 ms.
template <class Model>
Experiment<Model> experiment();
template <>
BeamExperiment experiment<CantileverModel>() {
  BeamExperiment ex = testing::paper_release(0.2);
  ex.structure.damping.alpha_per_s = 0.05;
  return ex;
}
template <>
PlateExperiment experiment<PlateModel>() {
  PlateExperiment ex;
  PlateSpec& p = ex.structure;
  p.length_m = 0.4;
  p.width_m = 0.204;
  p.thickness_m = 0.0004;
  p.density_kg_m3 = 7850;
  p.material = PlateMaterial::isotropic(2e11, 0.3);
  p.elements_x = 2;
  p.elements_y = 1;
  p.tip_body = PlateTipBodySpec{0.4, 0.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero()};
  p.damping.alpha_per_s = 0.05;
  ex.simulation.duration_s = 0.2;
  return ex;
}

Eigen::MatrixXd dense(const BandedMatrix& m) { return m.to_dense(); }
Eigen::MatrixXd dense(const Eigen::SparseMatrix<double>& m) { return Eigen::MatrixXd(m); }

template <class Model>
class Structure : public ::testing::Test {
 protected:
  using Vec = Eigen::Matrix<double, Model::kDim, 1>;
  static Vec tip_vector(double x, double y, double z) {
    Vec v = Vec::Zero();
    v[0] = x;
    v[1] = y;
    if constexpr (Model::kDim == 3) v[2] = z;
    return v;
  }
  Experiment<Model> ex_ = experiment<Model>();
  Model model_{ex_.structure};
  Parameters<double> p_ = model_.nominal_parameters();
};
using Models = ::testing::Types<CantileverModel, PlateModel>;
TYPED_TEST_SUITE(Structure, Models);

// straight: the undeformed structure at rest; the path starts at its marker.
TYPED_TEST(Structure, StraightIsTheReferenceConfigurationAtRest) {
  InitialCondition<TypeParam::kDim> ic;
  const State<double> s = initial_state(this->model_, ic, this->p_, this->ex_.simulation);
  EXPECT_EQ((s.q - this->model_.reference_configuration()).norm(), 0.0);
  EXPECT_EQ(s.v.norm(), 0.0);
  this->ex_.simulation.duration_s = 0.01;
  const auto path = simulate_marker(this->model_, this->ex_, this->p_);
  EXPECT_LT((path.position_m[0] - this->model_.template marker_position<double>(s.q)).norm(), 1e-15);
}

// static_tip_force: the static residual with that force on the tip vanishes (relative to the
// weight's generalized forces), at rest.
TYPED_TEST(Structure, StaticTipForceIsAnEquilibriumUnderThatForce) {
  InitialCondition<TypeParam::kDim> ic;
  ic.shape = InitialShape::kStaticTipForce;
  ic.tip_force_n = this->tip_vector(0.0, -0.3, 0.02);
  const State<double> s = initial_state(this->model_, ic, this->p_, this->ex_.simulation);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(this->model_.num_dofs());
  Eigen::VectorXd r, r_free;
  this->model_.residual(s.q, zero, zero, this->p_, 1.0, this->model_.tip_load(ic.tip_force_n), &r);
  this->model_.residual(this->model_.reference_configuration(), zero, zero, this->p_, 1.0,
                        this->model_.tip_load(ic.tip_force_n), &r_free);
  EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-7 * r_free.cwiseAbs().maxCoeff());
  EXPECT_EQ(s.v.norm(), 0.0);
}

// The generalized forces of a unit tip force are the transpose of the map from v to the tip's
// velocity (virtual work): G^T v equals d/dt of the tip frame's origin, by central differences.
TYPED_TEST(Structure, TipForceDirectionsAreTheTransposeOfTheTipVelocity) {
  const Eigen::MatrixXd G = this->model_.tip_force_directions();
  ASSERT_EQ(G.cols(), TypeParam::kDim);
  const Eigen::VectorXd q = this->model_.reference_configuration();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(q.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = std::sin(1.0 + 0.7 * static_cast<double>(i));
  const double h = 1e-6;
  const Eigen::Vector3d fd = (this->model_.tip_frame(q + h * v).origin_m - this->model_.tip_frame(q - h * v).origin_m) / (2 * h);
  const Eigen::VectorXd gv = G.transpose() * v;
  for (int c = 0; c < TypeParam::kDim; ++c) EXPECT_NEAR(gv[c], fd[c], 1e-8 * (1 + fd.norm())) << c;
}

// residual_with_tangents (what Newton calls when it will form a matrix) is the residual, and the
// tangents it leaves make the iteration matrix at the same q what it is without them; at another q
// they are not used. The matrix is the residual's derivative along a (q = q_b + c_k a,
// v = v_b + c_d a), by central differences (the tip bodies here are point masses on the tip node, so
// no velocity-dependent tangent is left out). Deformed state: 0.15 s into the damped release.
TYPED_TEST(Structure, ResidualWithTangentsServesTheIterationMatrixAtTheSameCoordinates) {
  using Model = TypeParam;
  this->ex_.simulation.duration_s = 0.15;
  std::vector<Eigen::VectorXd> shapes;
  simulate_marker(this->model_, this->ex_, this->p_, nullptr, &shapes);
  const Eigen::VectorXd q = shapes.back(), q_other = shapes[shapes.size() / 2];
  const Eigen::Index n = q.size();
  Eigen::VectorXd v(n), a(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = 0.3 * std::sin(0.3 + 1.1 * static_cast<double>(i)), a[i] = 5.0 * std::cos(0.7 * static_cast<double>(i));
  Eigen::VectorXd r, r_fused;
  typename Model::TangentCache cache;
  this->model_.residual(q, v, a, this->p_, &r);
  this->model_.residual_with_tangents(q, v, a, this->p_, &cache, &r_fused);
  EXPECT_LT((r_fused - r).cwiseAbs().maxCoeff(), 1e-12 * r.cwiseAbs().maxCoeff());
  const double cm = 1.0, cd = 5e-4, ck = 2.5e-7;  // h = 1 ms: gamma h, beta h^2
  typename Model::Matrix S = this->model_.make_matrix(), S_cached = this->model_.make_matrix();
  this->model_.iteration_matrix(q, cm, cd, ck, this->p_, 1.0, &S);
  this->model_.iteration_matrix(q, cm, cd, ck, this->p_, 1.0, &cache, &S_cached);
  const Eigen::MatrixXd Sd = dense(S);
  EXPECT_LT((dense(S_cached) - Sd).cwiseAbs().maxCoeff(), 1e-12 * Sd.cwiseAbs().maxCoeff());
  // At another q, tangents left at q are not used.
  this->model_.residual_with_tangents(q, v, a, this->p_, &cache, &r_fused);
  this->model_.iteration_matrix(q_other, cm, cd, ck, this->p_, 1.0, &S);
  this->model_.iteration_matrix(q_other, cm, cd, ck, this->p_, 1.0, &cache, &S_cached);
  EXPECT_LT((dense(S_cached) - dense(S)).cwiseAbs().maxCoeff(), 1e-12 * dense(S).cwiseAbs().maxCoeff());
  // Central differences of the residual along a few directions of a: 1 m/s^2 moves q by c_k = 2.5e-7 m,
  // small for the truncation (the residual is linear in v and a), large against the round-off of the
  // elastic forces.
  const double eps = 1.0;
  for (Eigen::Index j : {Eigen::Index(0), n / 3, n - 3}) {
    Eigen::VectorXd rp, rm;
    const Eigen::VectorXd e = Eigen::VectorXd::Unit(n, j) * eps;
    this->model_.residual(Eigen::VectorXd(q + ck * e), Eigen::VectorXd(v + cd * e), Eigen::VectorXd(a + e), this->p_, &rp);
    this->model_.residual(Eigen::VectorXd(q - ck * e), Eigen::VectorXd(v - cd * e), Eigen::VectorXd(a - e), this->p_, &rm);
    const Eigen::VectorXd fd = (rp - rm) / (2 * eps);
    EXPECT_LT((fd - Sd.col(j)).cwiseAbs().maxCoeff(), 1e-6 * Sd.col(j).cwiseAbs().maxCoeff()) << "column " << j;
  }
}

// The beam's linearised residual (element forces Q(e*) + K(e*) (e - e*) at e's values = e*), what a
// Jet run's derivative parts are iterated with, against the residual on Jets throughout (forward-mode
// differentiation of the element forces, a code path apart from the analytic tangent): equal in the
// values and the derivative parts to round-off, with derivative parts in q, v, a and every parameter;
// with beta in use it is the Jet residual itself.
TEST(BeamLinearisation, ResidualFromTheTangentsIsTheJetResidual) {
  using J = ceres::Jet<double, 3>;
  BeamExperiment ex = experiment<CantileverModel>();
  ex.structure.tip_body = TipBodySpec{0.03, {0.012, 0.006}, 2e-6};
  const CantileverModel model(ex.structure);
  ex.simulation.duration_s = 0.15;
  std::vector<Eigen::VectorXd> shapes;
  simulate_marker(model, ex, model.nominal_parameters(), nullptr, &shapes);
  const Eigen::VectorXd q0 = shapes.back();
  const Eigen::Index n = q0.size();
  VectorX<J> q(n), v(n), a(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = static_cast<double>(i);
    q[i] = J(q0[i]);
    v[i] = J(0.3 * std::sin(0.3 + 1.1 * x));
    a[i] = J(5.0 * std::cos(0.7 * x));
    q[i].v << 1e-3 * std::sin(x), 2e-3 * std::cos(2 * x), 0.0;
    v[i].v << 0.0, 0.1 * std::sin(3 * x), 0.2;
    a[i].v << 1.0, 0.0, -2.0 * std::cos(x);
  }
  BeamLinearisation lin;
  model.linearise(q0, &lin);
  for (double beta : {0.0, 1e-4}) {
    Parameters<J> p;
    p.stiffness_factor = J(1.1, 0);
    p.alpha_per_s = J(0.3, 1);
    p.tip_mass_factor = J(1.0, 2);
    p.beta_s = J(beta);
    VectorX<J> r, r_lin;
    model.residual(q, v, a, p, &r);
    model.residual(q, v, a, p, lin, &r_lin);
    const Eigen::MatrixXd P = parts_of(r), P_lin = parts_of(r_lin);
    for (int k = 0; k < P.cols(); ++k) {
      const double scale = P.col(k).cwiseAbs().maxCoeff();
      EXPECT_GT(scale, 0.0) << "part " << k;
      EXPECT_LT((P_lin.col(k) - P.col(k)).cwiseAbs().maxCoeff(), 1e-10 * scale) << "beta " << beta << ", part " << k;
    }
  }
}

// tip_velocity: the gravity equilibrium, the tip moving at the given velocity (G^T v0, exactly by
// construction), and the kinetic energy of the impulse in the modes the step resolves (omega h < 1):
// at least 99 % of it, the unresolved ones (omega h > 10) at most 1e-4 of it. A run follows.
TYPED_TEST(Structure, TipVelocityStrikesTheResolvedModes) {
  InitialCondition<TypeParam::kDim> ic;
  ic.shape = InitialShape::kTipVelocity;
  ic.tip_velocity_m_s = this->tip_vector(0.05, -0.3, 0.02);
  const SimulationSettings& sim = this->ex_.simulation;
  const State<double> s = initial_state(this->model_, ic, this->p_, sim);
  const Eigen::VectorXd qg = solve_static<TypeParam, double>(
      this->model_, this->p_, this->model_.tip_load(this->tip_vector(0, 0, 0)), this->model_.reference_configuration(),
      sim.statics);
  EXPECT_LT((s.q - qg).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((this->model_.tip_force_directions().transpose() * s.v - ic.tip_velocity_m_s).norm(), 1e-12);
  const std::vector<Mode> modes = linearized_modes(this->model_, s.q, this->p_, this->model_.num_dofs());
  typename TypeParam::Matrix M = this->model_.make_matrix();
  this->model_.iteration_matrix(s.q, 1.0, 0.0, 0.0, this->p_, 1.0, &M);
  const Eigen::MatrixXd Md = dense(M);
  // Modal kinetic energies (M-normalised shapes): resolved (omega h < 1), unresolved (omega h > 10), all.
  auto energies = [&](const Eigen::VectorXd& v) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    for (const Mode& m : modes) {
      const double k = 0.5 * std::pow(m.shape.dot(Md * v), 2);
      const double wh = m.omega_rad_s * sim.integrator.step_s;
      e[2] += k;
      if (wh < 1.0) e[0] += k;
      if (wh > 10.0) e[1] += k;
    }
    return e;
  };
  const Eigen::Vector3d e = energies(s.v);
  EXPECT_NEAR(e[2], 0.5 * s.v.dot(Md * s.v), 1e-9 * e[2]);  // the modes span the coordinates
  EXPECT_GT(e[0], 0.99 * e[2]);
  EXPECT_LT(e[1], 1e-4 * e[2]);
  // What the check tells apart: the same tip velocity given to the tip's coordinates alone (the
  // least-norm v with G^T v = tip velocity) puts 12 % (beam) and 30 % (plate) of its energy there.
  const Eigen::MatrixXd G = this->model_.tip_force_directions();
  const Eigen::VectorXd naive = G * (G.transpose() * G).ldlt().solve(ic.tip_velocity_m_s);
  const Eigen::Vector3d en = energies(naive);
  std::printf("%s: unresolved share %.2e (impulse) vs %.2e (tip coordinates alone)\n", TypeParam::kName, e[1] / e[2],
              en[1] / en[2]);
  EXPECT_GT(en[1], 0.05 * en[2]);
  Experiment<TypeParam> ex = this->ex_;
  ex.initial = ic;
  const auto path = simulate_marker(this->model_, ex, this->p_);
  for (const auto& x : path.position_m) ASSERT_TRUE(x.allFinite());
}

TYPED_TEST(Structure, MarkerFrameIsOrthonormalAtTheMarker) {
  InitialCondition<TypeParam::kDim> ic;
  ic.shape = InitialShape::kStaticTipForce;
  ic.tip_force_n = this->tip_vector(0.0, -0.3, 0.02);
  const State<double> s = initial_state(this->model_, ic, this->p_, this->ex_.simulation);
  const Frame f = this->model_.marker_frame(s.q);
  Eigen::Matrix3d A;
  A << f.t, f.n, f.w;
  EXPECT_LT((A.transpose() * A - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(A.determinant(), 1.0, 1e-12);
  const auto m = this->model_.template marker_position<double>(s.q);
  for (int c = 0; c < TypeParam::kDim; ++c) EXPECT_EQ(f.origin_m[c], m[c]);
  EXPECT_LT(f.t.dot(Eigen::Vector3d::UnitX()), 1.0);  // the sagging tip is turned
}

TYPED_TEST(Structure, LinearizedModesAreMassOrthonormal) {
  const Eigen::VectorXd q = this->model_.reference_configuration();
  Parameters<double> p = this->p_;
  typename TypeParam::Spec weightless = this->model_.spec();
  weightless.gravity_m_s2.setZero();
  const TypeParam model(weightless);
  const std::vector<Mode> modes = linearized_modes(model, q, p, 4);
  ASSERT_EQ(modes.size(), 4u);
  typename TypeParam::Matrix M = model.make_matrix();
  model.iteration_matrix(q, 1.0, 0.0, 0.0, p, 1.0, &M);
  const Eigen::MatrixXd Md = dense(M);
  for (size_t i = 0; i < modes.size(); ++i) {
    if (i > 0) {
      EXPECT_GE(modes[i].f_hz, modes[i - 1].f_hz);
    }
    EXPECT_NEAR(modes[i].zeta, p.alpha_per_s / (2 * modes[i].omega_rad_s), 1e-15);
    for (size_t j = 0; j < modes.size(); ++j)
      EXPECT_NEAR(modes[i].shape.dot(Md * modes[j].shape), i == j ? 1.0 : 0.0, 1e-9);
  }
}

}  // namespace
}  // namespace flexid::ancf
