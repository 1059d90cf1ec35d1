// The plate's Ceres fit against truth that is not the fit: synthetic 3D tracks simulated by ancf with
// known E and alpha (double, on the step grid, the fit's own mesh and step) plus seeded noise;
// derivatives against central differences of double simulations.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "fit_test_util.h"
#include "flexid/identify/fit.h"
#include "plate_test_util.h"

namespace flexid::identify {
namespace {

using testing::paper_plate;
using testing::sanitized;
using testing::synthetic_plate_track;

// d r / d u of the plate's 3D residuals from one Jet simulation against central differences of
// double simulations, for every unknown at once (8 unknowns, the Jet<4> path). Steps: relative 1e-3
// (E, tip mass), absolute for alpha 1e-3 /s, beta 2e-5 s (2 % of the 1 / omega ~ 1e-3 s of the modes
// that beta damps), t0 1e-5 s, rotation 1e-5, offsets 1e-5 m. The integrator's Newton tolerance is
// 1e-10 of the length here (4e-11 m): at the plate's default 1e-8 the Jet and double runs, which take
// different Newton paths, differ by ~1e-9 m, and that noise over the smallest column times its step
// (beta's) was 2e-3 of the column. Now noise is below 1e-5 of every column and the O(step^2)
// truncation below 5e-4 (beta's (2e-5 / 1e-3)^2); the columns must agree to 1e-3 of their norm
// (measured: 2e-7 for E, 5e-9 for alpha, 2.8e-4 for beta, 3e-7 for the tip mass).
TEST(PlateFitDerivatives, JacobianMatchesCentralDifferencesOfDoubleSimulations) {
  ancf::PlateExperiment ex = paper_plate(2, 1);
  ex.simulation.integrator.tolerance = 1e-10;
  const double duration = sanitized() ? 0.1 : 0.3;
  const MeasuredPath track = synthetic_plate_track(ex, 250, duration, 1e-4, 7);
  FitOptions o;
  o.fit_beta = o.fit_time_shift = o.fit_calibration = o.fit_tip_mass = true;
  const std::vector<std::string> names = fit_unknown_names(o);
  ASSERT_EQ(names.size(), 8u);
  Eigen::VectorXd u(8);
  u << 2.1e11, 0.06, 5e-5, 0.012, 0.01, 1e-3, -2e-3, 0.41;
  const std::vector<double> step = {2.1e11 * 1e-3, 1e-3, 2e-5, 1e-5, 1e-5, 1e-5, 1e-5, 0.41 * 1e-3};
  Eigen::VectorXd r;
  const Eigen::MatrixXd J = testing::checked_fit_jacobian(ex, track, o, u, step, 1e-3, &r, /*print=*/true);
  ASSERT_EQ(J.rows(), 3 * static_cast<int>(track.size()));
  // The z rows carry derivatives too (the plate moves in z under the tip force's 0.05 N).
  double z_norm = 0;
  for (int k = 0; k < static_cast<int>(track.size()); ++k) z_norm += J.row(3 * k + 2).head(2).squaredNorm();
  EXPECT_GT(z_norm, 0.0);
}

// The residuals at the truth minus the noise-free path: equal to minus the noise (the simulated
// marker is the same ancf run that made the track), in x, y and z.
TEST(PlateFitDerivatives, ResidualsAreSimulatedMinusMeasured) {
  const ancf::PlateExperiment ex = paper_plate(2, 1);
  const MeasuredPath noisy = synthetic_plate_track(ex, 250, 0.2, 1e-4, 3);
  const MeasuredPath clean = synthetic_plate_track(ex, 250, 0.2, 0.0, 3);
  Eigen::VectorXd u(2), r;
  u << 2e11, 0.05;
  fit_residuals(ex, noisy, FitOptions{}, u, &r);
  ASSERT_EQ(r.size(), 3 * static_cast<int>(noisy.size()));
  for (size_t k = 0; k < noisy.size(); ++k) {
    EXPECT_NEAR(r[3 * k], clean.x_m[k] - noisy.x_m[k], 1e-12);
    EXPECT_NEAR(r[3 * k + 1], clean.y_m[k] - noisy.y_m[k], 1e-12);
    EXPECT_NEAR(r[3 * k + 2], clean.z_m[k] - noisy.z_m[k], 1e-12);
  }
  // A 2D track: two residuals per frame, the same x and y.
  MeasuredPath flat = noisy;
  flat.z_m.clear();
  Eigen::VectorXd r2;
  fit_residuals(ex, flat, FitOptions{}, u, &r2);
  ASSERT_EQ(r2.size(), 2 * static_cast<int>(noisy.size()));
  for (size_t k = 0; k < noisy.size(); ++k) EXPECT_DOUBLE_EQ(r2[2 * k + 1], r[3 * k + 1]);
}

struct Recovery {
  FitSummary fit;
  double seconds = 0;
};

// Truth E = 200 GPa, alpha = 0.05 /s; the fit starts from E = 230 GPa (+15 %) and alpha = 0.
Recovery recover(bool with_z, double duration_s) {
  const ancf::PlateExperiment truth = paper_plate(2, 1);
  const MeasuredPath track = synthetic_plate_track(truth, 250, duration_s, 1e-4, 11, with_z);
  ancf::PlateExperiment start = truth;
  start.structure.material = ancf::PlateMaterial::isotropic(2.3e11, 0.3);
  start.structure.damping.alpha_per_s = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  Recovery out;
  // The sanitized build leaves out the uncertainty budget (19 simulations; its own tests cover it).
  FitOptions o;
  o.uncertainty.enabled = !sanitized();
  out.fit = fit(start, track, o);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s\n  wall %.2f s\n", out.fit.brief_report().c_str(), out.seconds);
  for (const auto& l : out.fit.estimate_log) std::printf("  %s\n", l.c_str());
  return out;
}

// Tolerances: E within 0.5 % and alpha within 10 % of the truth (the acceptance bars). With 0.1 mm of noise
// on ~750 frames of a ~9 mm oscillation the stds are ~0.01 % (E) and ~1 % (alpha); truth and fit
// share mesh and step, so only the noise separates them.
TEST(PlateFitRecovery, ThreeDimensionalTrackFromFifteenPercentOff) {
  const Recovery rc = recover(true, sanitized() ? 1.5 : 3.0);
  const FitSummary& s = rc.fit;
  EXPECT_EQ(s.dimensions, 3);
  EXPECT_EQ(s.z_fit_m.size(), s.x_fit_m.size());
  EXPECT_NEAR(s.youngs_modulus_pa, 2e11, 0.005 * 2e11);
  EXPECT_NEAR(s.alpha_per_s, 0.05, 0.005);
  EXPECT_TRUE(s.converged) << untrusted_reason(s.warnings);
  // The residual is the noise: rms within 20 % of 0.1 mm.
  EXPECT_NEAR(s.rms_residual_m, 1e-4, 2e-5);
}

TEST(PlateFitRecovery, TwoDimensionalTrackWorksToo) {
  if (sanitized()) GTEST_SKIP() << "the 3D recovery covers the sanitized build";
  const Recovery rc = recover(false, 3.0);
  const FitSummary& s = rc.fit;
  EXPECT_EQ(s.dimensions, 2);
  // The fitted z is reported for a plate even when the track has none (one camera, a planar
  // calibration): the tip force's 0.05 N across the width moves it by ~0.1 mm.
  ASSERT_EQ(s.z_fit_m.size(), s.x_fit_m.size());
  for (double z : s.z_fit_m) ASSERT_LT(std::abs(z), 1e-3);
  EXPECT_NEAR(s.youngs_modulus_pa, 2e11, 0.005 * 2e11);
  EXPECT_NEAR(s.alpha_per_s, 0.05, 0.005);
}

TEST(PlateFitOptions, BadTracksAreInvalidArguments) {
  const ancf::PlateExperiment ex = paper_plate(2, 1);
  MeasuredPath m = synthetic_plate_track(ex, 250, 0.05, 0.0, 1);
  MeasuredPath short_z = m;
  short_z.z_m.pop_back();
  EXPECT_THROW(fit(ex, short_z), std::invalid_argument);
  MeasuredPath nan_z = m;
  nan_z.z_m[3] = std::nan("");
  EXPECT_THROW(fit(ex, nan_z), std::invalid_argument);
  // The beam takes no z.
  const ancf::BeamExperiment beam = testing::paper_case(2, 0.1);
  MeasuredPath beam_track = testing::synthetic_track(beam, 250, 0.05, 0, 0, 0);
  beam_track.z_m.assign(beam_track.size(), 0.0);
  EXPECT_THROW(fit(beam, beam_track), std::invalid_argument);
}

}  // namespace
}  // namespace flexid::identify

namespace flexid::identify {
namespace {

using testing::paper_plate;
using testing::sanitized;
using testing::synthetic_plate_track;

// The paper's plate with the marker on the free edge's corner nearest the camera of
// videos/plate/calibration.yaml (35 degrees to the side of z, 1 m away).
ancf::PlateExperiment corner_marker_plate() {
  ancf::PlateExperiment ex = paper_plate(2, 1);
  ex.structure.marker_attachment_m = 0.102;
  return ex;
}

// Through a camera (a pinhole written out in fit_test_util.h, not the tracker's model): the Jet
// Jacobian of the pixel residuals, chained through the projection's derivative, against central
// differences; the steps, tolerance and Newton tolerance of the 3D check above but beta's, 5e-6 s:
// the corner also sees the plate's twist, whose higher frequencies beta damps more, and the O(step^2)
// truncation was 3.5e-3 of the column at 2e-5 s (measured 2.1e-4 at 5e-6 s).
TEST(PlateFitDerivatives, JacobianThroughACameraMatchesCentralDifferences) {
  ancf::PlateExperiment ex = corner_marker_plate();
  ex.simulation.integrator.tolerance = 1e-10;
  const testing::PinholeObservation camera = testing::oblique_camera();
  MeasuredPath track = synthetic_plate_track(ex, 250, sanitized() ? 0.1 : 0.3, 0.0, 7);
  testing::add_pixels(camera, 0.05, 8, &track);
  FitOptions o;
  o.fit_beta = o.fit_time_shift = o.fit_calibration = o.fit_tip_mass = true;
  Eigen::VectorXd u(8);
  u << 2.1e11, 0.06, 5e-5, 0.012, 0.01, 1e-3, -2e-3, 0.41;
  const std::vector<double> step = {2.1e11 * 1e-3, 1e-3, 5e-6, 1e-5, 1e-5, 1e-5, 1e-5, 0.41 * 1e-3};
  Eigen::VectorXd r;
  const Eigen::MatrixXd J = testing::checked_fit_jacobian(ex, track, o, u, step, 1e-3, &r, true, &camera);
  ASSERT_EQ(J.rows(), 2 * static_cast<int>(track.size()));
}

// From pixels alone (the world columns are NaN, so they cannot be read): E within 0.5 % and alpha
// within 10 % from a start 15 % off (the acceptance bars), converged, and the residual the pixel noise
// (0.05 px times the metres per pixel at the target, 0.7 mm/px here: 3.6e-5 m, within 20 %).
TEST(PlateFitRecovery, OneCameraFromFifteenPercentOff) {
  if (sanitized()) GTEST_SKIP() << "the camera Jacobian covers the sanitized build";
  const ancf::PlateExperiment truth = corner_marker_plate();
  const testing::PinholeObservation camera = testing::oblique_camera();
  MeasuredPath track = synthetic_plate_track(truth, 250, 2.5, 0.0, 11);
  testing::add_pixels(camera, 0.05, 12, &track);
  for (double& x : track.x_m) x = std::nan("");
  for (double& y : track.y_m) y = std::nan("");
  track.z_m.clear();
  ancf::PlateExperiment start = truth;
  start.structure.material = ancf::PlateMaterial::isotropic(2.3e11, 0.3);
  start.structure.damping.alpha_per_s = 0.0;
  const FitSummary s = fit(start, track, FitOptions{}, &camera);
  std::printf("%s\n", s.brief_report().c_str());
  EXPECT_EQ(s.observation, "camera");
  EXPECT_EQ(s.dimensions, 2);
  EXPECT_NEAR(s.youngs_modulus_pa, 2e11, 0.005 * 2e11);
  EXPECT_NEAR(s.alpha_per_s, 0.05, 0.005);
  EXPECT_TRUE(s.converged) << untrusted_reason(s.warnings);
  EXPECT_NEAR(s.rms_residual_m, 0.05 * camera.metres_per_unit(), 0.2 * 0.05 * camera.metres_per_unit());
  // The fitted world path is the simulated corner, the predicted pixels its projection.
  ASSERT_EQ(s.predicted.size(), track.size());
  EXPECT_NEAR(s.z_fit_m.front(), 0.102, 1e-3);
}

}  // namespace
}  // namespace flexid::identify
