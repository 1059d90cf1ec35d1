// Synthetic tracks for the fit's tests: the ANCF simulation with known parameters, sampled at frame
// times on the simulator's output grid (no interpolation), plus seeded Gaussian noise.
#pragma once

#include <cmath>
#include <limits>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "flexid/ancf/experiments.h"
#include "flexid/ancf/simulate.h"
#include "flexid/identify/fit.h"

namespace flexid::identify::testing {

/// The paper's beam: L = 0.4 m, d = 1 mm, steel, a 20 g tip mass, released straight, at 1 ms.
inline ancf::BeamExperiment paper_case(int elements = 8, double duration_s = 6.0) {
  ancf::BeamExperiment ex;
  ex.structure.length_m = 0.4;
  ex.structure.section = ancf::CrossSection::circle(1e-3);
  ex.structure.density_kg_m3 = 7850;
  ex.structure.youngs_modulus_pa = 2e11;
  ex.structure.elements = elements;
  ex.structure.tip_body = ancf::TipBodySpec{0.020, {0, 0}, 0.0};
  ex.structure.damping.alpha_per_s = 0.02;
  ex.simulation.duration_s = duration_s;
  ex.simulation.integrator.step_s = 1e-3;
  return ex;
}

/// Frames k / fps for k = 0 .. duration * fps, the marker at simulated time k / fps + t0 (which
/// must lie on the simulator's step grid), plus N(0, noise^2) on x and y.
inline MeasuredPath synthetic_track(const ancf::BeamExperiment& truth, double fps, double duration_s,
                                    double t0_s, double noise_m, unsigned seed) {
  ancf::BeamExperiment ex = truth;
  const double h = ex.simulation.integrator.step_s;
  ex.simulation.duration_s = duration_s + std::max(t0_s, 0.0) + 2 * h;
  // Fixed steps, as the fit's model takes them: a same-model truth is the fit's own model. (Error-
  // controlled, as simulate runs it, the 2-element paper case at 1 ms splits 3 steps in 4 and its
  // truth moves the fitted E by about 0.6 %: the coarse model's time error, not a fit's.)
  ex.simulation.integrator.local_error_tolerance = std::numeric_limits<double>::infinity();
  const ancf::MarkerPath<double, 2> path = ancf::simulate_marker(ex);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_m);
  MeasuredPath m;
  const int frames = static_cast<int>(std::floor(duration_s * fps + 1e-9)) + 1;
  for (int k = 0; k < frames; ++k) {
    const double t = k / fps, ts = t + t0_s;
    const double steps = ts / h;
    const long i = std::lround(steps);
    if (std::abs(steps - static_cast<double>(i)) > 1e-6) throw std::logic_error("frame time off the step grid");
    Eigen::Vector2d p = i <= 0 ? path.position_m[0] : path.position_m[static_cast<size_t>(i)];
    m.t_s.push_back(t);
    m.x_m.push_back(p.x() + noise(rng));
    m.y_m.push_back(p.y() + noise(rng));
  }
  return m;
}

/// The fit's Jet Jacobian at the unknowns u (SI units) against central differences of double
/// simulations with the given steps: every column within rel_tol in |J - FD| / |J| and not zero, and
/// the Jet run's residuals equal to the double run's (1e-9 m). Returns J, the residuals into *r.
/// For the beam's and the plate's fit_residuals alike.
/// `observation` null: the track's world coordinates.
template <typename Experiment>
Eigen::MatrixXd checked_fit_jacobian(const Experiment& ex, const MeasuredPath& track, const FitOptions& o,
                                     const Eigen::VectorXd& u, const std::vector<double>& step, double rel_tol,
                                     Eigen::VectorXd* r, bool print = false, const Observation* observation = nullptr) {
  const std::vector<std::string> names = fit_unknown_names(o);
  Eigen::MatrixXd J;
  fit_residuals(ex, track, o, u, r, &J, observation);
  Eigen::VectorXd r_double;
  fit_residuals(ex, track, o, u, &r_double, nullptr, observation);
  EXPECT_LT((*r - r_double).cwiseAbs().maxCoeff(), 1e-9) << "Jet values equal the double simulation's";
  for (int j = 0; j < static_cast<int>(u.size()); ++j) {
    Eigen::VectorXd up = u, um = u, rp, rm;
    up[j] += step[static_cast<size_t>(j)];
    um[j] -= step[static_cast<size_t>(j)];
    fit_residuals(ex, track, o, up, &rp, nullptr, observation);
    fit_residuals(ex, track, o, um, &rm, nullptr, observation);
    const Eigen::VectorXd fd = (rp - rm) / (2 * step[static_cast<size_t>(j)]);
    const double err = (J.col(j) - fd).norm() / J.col(j).norm();
    if (print) std::printf("  %-18s |J| %.4e  |J - FD| / |J| %.2e\n", names[j].c_str(), J.col(j).norm(), err);
    EXPECT_LT(err, rel_tol) << names[j] << ": |J - FD| / |J| = " << err;
    EXPECT_GT(J.col(j).norm(), 0.0) << names[j];
  }
  return J;
}

/// A pinhole camera (no lens) as the fit's observation, written out here (not the tracker's
/// OpenCV model): u = f X_c / Z_c + c_u, v = f Y_c / Z_c + c_v, X_c = R X_w + t, residuals in metres
/// at `reference` (Z_ref / f per pixel).
class PinholeObservation : public Observation {
 public:
  PinholeObservation(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double f, double cu, double cv,
                     const Eigen::Vector3d& reference)
      : R_(R), t_(t), f_(f), cu_(cu), cv_(cv), mpp_((R * reference + t).z() / f) {}
  std::string name() const override { return "camera"; }
  int dimensions() const override { return 2; }
  void check(const MeasuredPath& m) const override {
    if (m.u_px.size() != m.size() || m.v_px.size() != m.size()) throw std::invalid_argument("no u_px, v_px");
  }
  Eigen::Vector3d measured(const MeasuredPath& m, size_t k) const override { return {m.u_px[k], m.v_px[k], 0.0}; }
  Eigen::Vector3d predict(const Eigen::Vector3d& p, Eigen::Matrix3d* J) const override {
    const Eigen::Vector3d c = R_ * p + t_;
    if (J) {
      J->setZero();
      J->row(0) = f_ / c.z() * (R_.row(0) - c.x() / c.z() * R_.row(2));
      J->row(1) = f_ / c.z() * (R_.row(1) - c.y() / c.z() * R_.row(2));
    }
    return {f_ * c.x() / c.z() + cu_, f_ * c.y() / c.z() + cv_, 0.0};
  }
  double metres_per_unit() const override { return mpp_; }

 private:
  Eigen::Matrix3d R_;
  Eigen::Vector3d t_;
  double f_, cu_, cv_, mpp_;
};

/// The camera of videos/plate/calibration.yaml: 1 m from the tip region, 35 degrees to the side.
inline PinholeObservation oblique_camera() {
  Eigen::Matrix3d R;
  R << 0.819152044289, 0.0, -0.573576436351, 0.119253246695, -0.978147600734, 0.170311286565, -0.561042415054,
      -0.207911690818, -0.801251606757;
  return PinholeObservation(R, Eigen::Vector3d(-0.140887351404, -0.226292620948, 1.102676209118), 1250, 320, 240,
                            Eigen::Vector3d(0.29, -0.25, 0.1));
}

/// The track's world points seen by the camera, plus N(0, noise^2) px on u and v.
inline void add_pixels(const Observation& camera, double noise_px, unsigned seed, MeasuredPath* m) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_px);
  m->u_px.clear();
  m->v_px.clear();
  for (size_t k = 0; k < m->size(); ++k) {
    const Eigen::Vector3d uv = camera.predict({m->x_m[k], m->y_m[k], m->z_m.empty() ? 0.0 : m->z_m[k]}, nullptr);
    m->u_px.push_back(uv.x() + noise(rng));
    m->v_px.push_back(uv.y() + noise(rng));
  }
}

inline bool sanitized() {
  const char* s = std::getenv("FLEXID_SANITIZED");
  return s && s[0] == '1';
}

}  // namespace flexid::identify::testing
