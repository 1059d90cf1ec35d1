// The linearised and static ANCF cantilever against references that are not this code: the
// Euler–Bernoulli frequency equation (bare and with a tip body), Mattiasson's elastica table, a
// shooting solution of the extensible elastica ODE written here, and Exudyn's ANCFCable2D.
#include <cmath>

#include <gtest/gtest.h>

#include "flexid/ancf/modal.h"
#include "flexid/identify/cantilever_frequency.h"
#include "paper_case.h"

namespace flexid::ancf {
namespace {

using testing::paper_beam;

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

// omega_k = lambda_k^2 sqrt(EI / (rho A L^4)).
double beam_omega(const CantileverSpec& b, double lambda) {
  const double EI = b.youngs_modulus_pa * b.section.second_moment_m4(), m = b.mass_per_length_kg_m();
  return lambda * lambda * std::sqrt(EI / (m * std::pow(b.length_m, 4)));
}

std::vector<Mode> modes_about_straight(const CantileverSpec& b, int count) {
  const CantileverModel model(b);
  return linearized_modes(model, model.reference_configuration(), model.nominal_parameters(), count);
}

// (1) Bare cantilever, no gravity, linearised about straight: beta L = 1.87510, 4.69409, 7.85476
// (1 + cosh cos = 0). Cubic Hermite elements converge as h^4 in frequency: at 8 elements modes 1
// and 2 are within 1e-5 and 1e-4, so 0.1 % (the required bound) has a wide margin; mode 3 within 0.1 %.
TEST(Reference, BareCantileverFrequencies) {
  const CantileverSpec b = paper_beam(8, 0.0, 0.0);
  const auto modes = modes_about_straight(b, 3);
  const double lambda[3] = {1.87510407, 4.69409113, 7.85475744};
  for (int k = 0; k < 3; ++k)
    EXPECT_LT(rel(modes[k].omega_rad_s, beam_omega(b, lambda[k])), 1e-3) << "mode " << k + 1;
  // The axial modes (~1e5 rad/s) do not mix into the bending ones.
  EXPECT_NEAR(modes[0].f_hz, 1.87510407 * 1.87510407 * std::sqrt(b.youngs_modulus_pa * b.section.second_moment_m4() /
                                                               (b.mass_per_length_kg_m() * std::pow(0.4, 4))) /
                                 (2 * M_PI),
              1e-3 * modes[0].f_hz);
}

// (2) With a tip body: the exact frequency equation of flexid::identify (validated there against
// published roots; checked here too). The tip body's J is about its centre of mass, which with a
// zero offset is the attachment point of the equation. 0.1 % at 8 elements.
TEST(Reference, TipMassAndRotaryInertiaFrequencies) {
  struct Case { double mu, j, l1, l2; };
  const Case cases[] = {{1.0, 0.0, 1.247917, 4.031139}, {8.1, 0.0, 0.774537, 3.941198}, {1.0, 0.1, 1.195670, 2.505060}};
  for (const Case& c : cases) {
    const auto roots = identify::cantilever_frequency_parameters(c.mu, c.j, 2);
    ASSERT_EQ(roots.size(), 2u);
    EXPECT_NEAR(roots[0], c.l1, 2e-6);  // the published roots, 7 digits
    EXPECT_NEAR(roots[1], c.l2, 2e-6);
    CantileverSpec b = paper_beam(8, 0.0, 0.0);
    const double rhoAL = b.mass_per_length_kg_m() * b.length_m;
    b.tip_body = TipBodySpec{c.mu * rhoAL, {0, 0}, c.j * rhoAL * b.length_m * b.length_m};
    const auto modes = modes_about_straight(b, 2);
    for (int k = 0; k < 2; ++k)
      EXPECT_LT(rel(modes[k].omega_rad_s, beam_omega(b, roots[k])), 1e-3)
          << "mu " << c.mu << " j " << c.j << " mode " << k + 1;
  }
}

struct TipResult { Eigen::Vector2d u; double rotation; };

TipResult static_tip(const CantileverSpec& b, const Eigen::Vector2d& force) {
  const CantileverModel model(b);
  const Eigen::VectorXd q =
      solve_static<CantileverModel, double>(model, model.nominal_parameters(), force, model.reference_configuration());
  const Eigen::Vector4d tip = q.tail<4>();
  return {tip.head<2>() - Eigen::Vector2d(b.length_m, 0), std::atan2(tip[3], tip[2])};
}

// (3a) Mattiasson (1981), the inextensible elastica under a transverse tip force, k = P L^2 / EI.
// The paper's wire has EA / EI = 16 / d^2 = 1.6e7 m^-2: the axial strain P / EA is below 4e-6 at
// k = 10, its effect on u, v below 1e-5 relative. 16 elements; 0.1 % as required (the table
// has 5 digits: 2e-5 relative at worst).
TEST(Reference, MattiassonElastica) {
  struct Row { double k, v, u, rot; };
  const Row rows[] = {{1, 0.30172, 0.05643, 0.46135}, {2, 0.49346, 0.16064, -1},
                      {5, 0.71379, 0.38763, -1},      {10, 0.81061, 0.55500, 1.43029}};
  CantileverSpec b = paper_beam(16, 0.0, 0.0);
  const double EI = b.youngs_modulus_pa * b.section.second_moment_m4(), L = b.length_m;
  for (const Row& r : rows) {
    const TipResult t = static_tip(b, {0, -r.k * EI / (L * L)});
    EXPECT_LT(rel(-t.u.y() / L, r.v), 1e-3) << "k " << r.k;
    EXPECT_LT(rel(-t.u.x() / L, r.u), 1e-3) << "k " << r.k;
    if (r.rot > 0) {
      EXPECT_LT(rel(-t.rotation, r.rot), 1e-3) << "k " << r.k;
    }
  }
}

// The extensible elastica with the model's strain measures (eps = |r'| - 1, theta' per undeformed
// length): x' = (1+eps) cos th, y' = (1+eps) sin th, th' = m / EI, m' = P (1+eps) cos th,
// eps = -P sin th / EA, th(0) = 0, m(L) = 0; shooting on m(0) with RK4 (4000 steps, error ~1e-13).
Eigen::Vector2d elastica_tip(double L, double EA, double EI, double P) {
  auto run = [&](double m0, Eigen::Vector2d* tip) {
    Eigen::Vector4d y(0, 0, 0, m0);  // x, y, theta, m
    auto f = [&](const Eigen::Vector4d& s) {
      const double eps = -P * std::sin(s[2]) / EA, st = 1 + eps;
      return Eigen::Vector4d(st * std::cos(s[2]), st * std::sin(s[2]), s[3] / EI, P * st * std::cos(s[2]));
    };
    const int n = 4000;
    const double h = L / n;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector4d k1 = f(y), k2 = f(y + 0.5 * h * k1), k3 = f(y + 0.5 * h * k2), k4 = f(y + h * k3);
      y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    if (tip) *tip = y.head<2>();
    return y[3];
  };
  double a = -P * L, b = -0.5 * P * L;  // the root moment lies between -P L (rigid) and the bent value
  double fa = run(a, nullptr), fb = run(b, nullptr);
  for (int it = 0; it < 60 && std::abs(fb) > 1e-14 * P * L; ++it) {  // secant
    const double c = b - fb * (b - a) / (fb - fa);
    a = b, fa = fb, b = c, fb = run(b, nullptr);
  }
  Eigen::Vector2d tip;
  run(b, &tip);
  return tip - Eigen::Vector2d(L, 0);
}

// (3b) The extensible case: L = 2, b = h = 0.1, E = 2.07e11, P = 3 EI / L^2: u = -0.508537304,
// v = -1.207239855. The ODE above reproduces them to 1e-8; the FE with 64 elements
// must be within 1e-5 relative (its discretisation error is ~1e-7 there).
TEST(Reference, ExtensibleElastica) {
  CantileverSpec b;
  b.length_m = 2.0;
  b.section = CrossSection::rectangle(0.1, 0.1);
  b.density_kg_m3 = 7850;
  b.youngs_modulus_pa = 2.07e11;
  b.elements = 64;
  b.gravity_m_s2.setZero();
  const double EA = b.youngs_modulus_pa * b.section.area_m2(), EI = b.youngs_modulus_pa * b.section.second_moment_m4();
  const double P = 3 * EI / (b.length_m * b.length_m);
  const Eigen::Vector2d ode = elastica_tip(b.length_m, EA, EI, P);
  EXPECT_NEAR(ode.x(), -0.508537304, 1e-8);
  EXPECT_NEAR(ode.y(), -1.207239855, 1e-8);
  const TipResult t = static_tip(b, {0, -P});
  EXPECT_LT(rel(t.u.x(), -0.508537304), 1e-5);
  EXPECT_LT(rel(t.u.y(), -1.207239855), 1e-5);
  // The inextensible elastica (EA -> infinity) differs by ~1e-3: the test sees extensibility.
  const Eigen::Vector2d inext = elastica_tip(b.length_m, 1e6 * EA, EI, P);
  EXPECT_NEAR(inext.x(), -0.50884, 2e-5);
  EXPECT_NEAR(inext.y(), -1.20650, 2e-5);
}

// (6a) Exudyn's ANCFCable2D on the same model (8 elements, 20 g point mass, gravity): the static tip
// displacement (-0.1131, -0.2522) m within 1.5e-3 m, and the linearised frequencies about that
// equilibrium 1.093, 8.89, 54.2 Hz within 0.5 % (the required bounds; Exudyn's numbers have 3-4 digits).
// Modes 2 and 3 differ by more with flexid's default integration, and that is membrane locking in
// the peer: with the axial term fully integrated (3 or 4 Gauss points, as Exudyn does) flexid gives
// Exudyn's 8.89 and 54.2 Hz; with 2 axial points (flexid's default) 8 elements already give the
// converged (64-element) 8.729 and 52.30 Hz, 1.8 % and 3.5 % lower.
struct SagResult { Eigen::Vector2d u; std::vector<Mode> modes; };
SagResult sag(int elements, int axial_points) {
  CantileverSpec b = paper_beam(elements);
  b.integration.axial_points = axial_points;
  const CantileverModel model(b);
  const Eigen::VectorXd q = solve_static<CantileverModel, double>(model, model.nominal_parameters(),
                                                                  Eigen::Vector2d::Zero(), model.reference_configuration());
  return {q.tail<4>().head<2>() - Eigen::Vector2d(0.4, 0), linearized_modes(model, q, model.nominal_parameters(), 3)};
}

TEST(Reference, ExudynStaticsAndModesAboutTheSag) {
  const SagResult ours = sag(8, BeamIntegration{}.axial_points);
  EXPECT_NEAR(ours.u.x(), -0.1131, 1.5e-3);
  EXPECT_NEAR(ours.u.y(), -0.2522, 1.5e-3);
  EXPECT_LT(rel(ours.modes[0].f_hz, 1.093), 5e-3);
  // The peer's integration reproduces the peer: within 0.5 % in all three modes.
  const SagResult full = sag(8, 4);
  EXPECT_NEAR(full.u.x(), -0.1131, 1.5e-3);
  EXPECT_NEAR(full.u.y(), -0.2522, 1.5e-3);
  EXPECT_LT(rel(full.modes[0].f_hz, 1.093), 5e-3);
  EXPECT_LT(rel(full.modes[1].f_hz, 8.89), 5e-3);
  EXPECT_LT(rel(full.modes[2].f_hz, 54.2), 5e-3);
  // The default at 8 elements is the converged answer (64 elements) to 0.1 %, and below the peer's.
  const SagResult fine = sag(64, BeamIntegration{}.axial_points);
  for (int k = 0; k < 3; ++k) EXPECT_LT(rel(ours.modes[k].f_hz, fine.modes[k].f_hz), 1e-3) << "mode " << k + 1;
  EXPECT_LT(rel(ours.u.y(), fine.u.y()), 1e-4);
  EXPECT_LT(ours.modes[1].f_hz, 8.89 * 0.99);
  EXPECT_LT(ours.modes[2].f_hz, 54.2 * 0.98);
}

}  // namespace
}  // namespace flexid::ancf
