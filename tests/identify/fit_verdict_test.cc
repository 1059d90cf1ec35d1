// When the fit can and cannot be trusted, on tracks from a finer, differently stepped model than
// the fit's: a 30 fps record of a 7.6 Hz strip (4 samples per period) fitted from starts 100 times
// off, and the same record begun 0.5 s before the release, which no fit with t0 = 0 can follow.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "fit_test_util.h"
#include "flexid/identify/fit.h"
#include "flexid/identify/plausibility.h"

namespace flexid::identify {
namespace {

// A steel strip 0.33 m x 20 mm x 1 mm, horizontal, bending in the vertical plane under gravity
// (f1 = 7.6 Hz), released from a 0.2 N static tip force, alpha 0.3 1/s. The truth: 16 elements at
// 1/3000 s (frame times on its grid).
ancf::BeamExperiment strip(int elements, double step_s, double youngs_modulus_pa) {
  ancf::BeamExperiment ex;
  ex.structure.length_m = 0.33;
  ex.structure.section = ancf::CrossSection::rectangle(0.02, 0.001);
  ex.structure.density_kg_m3 = 7850;
  ex.structure.youngs_modulus_pa = youngs_modulus_pa;
  ex.structure.elements = elements;
  ex.structure.damping.alpha_per_s = 0.3;
  ex.initial.shape = ancf::InitialShape::kStaticTipForce;
  ex.initial.tip_force_n = Eigen::Vector2d(0.0, -0.2);
  ex.simulation.duration_s = 5.0;
  ex.simulation.integrator.step_s = step_s;
  return ex;
}

// The fit's defaults; the sanitized build leaves out the uncertainty budget (its own tests cover
// it there): these tests are about the verdict, and each budget is 15 more simulations.
FitOptions verdict_options() {
  FitOptions o;
  o.uncertainty.enabled = !testing::sanitized();
  return o;
}

bool has(const FitSummary& s, const std::string& code, Severity severity) {
  for (const Warning& w : s.warnings)
    if (w.code == code && w.severity == severity) return true;
  return false;
}

// E 100 times too low or too high: the period secant cannot get there (too few cycles in the head at
// that E, or an aliased period at 30 fps); the coarse scan does. E then within 0.3 % of the truth
// (the 8- vs 16-element mesh and the steps differ: +0.03 % measured) and alpha within 5 % (measured
// -3.5 %, 3 of its std); trusted, with the estimate's caveat on E.
TEST(FitVerdict, FewSamplesPerPeriodAndAStartFarOffAreRescuedByTheScan) {
  const double h_truth = 1.0 / 3000.0;
  const MeasuredPath track = testing::synthetic_track(strip(16, h_truth, 2.05e11), 30.0, 5.0, 0.0, 2e-4, 3);
  // The sanitized build runs the soft start only (the same scan; each start is minutes there).
  const std::vector<double> starts = testing::sanitized() ? std::vector<double>{2.05e9} : std::vector<double>{2.05e9, 2.05e13};
  for (double start : starts) {
    const FitSummary s = fit(strip(8, 1e-3, start), track, verdict_options());
    std::printf("start %.3g Pa: E %.6g Pa, alpha %.5g 1/s\n", start, s.youngs_modulus_pa, s.alpha_per_s);
    EXPECT_NEAR(s.youngs_modulus_pa, 2.05e11, 0.003 * 2.05e11);
    EXPECT_NEAR(s.alpha_per_s, 0.3, 0.05 * 0.3);
    EXPECT_TRUE(s.trusted()) << untrusted_reason(s.warnings);
    EXPECT_TRUE(has(s, "estimate_fallback", Severity::kWarning));
  }
}

// The record starts 0.5 s before the release (the hand still holds the tip): with t0 fixed at 0 the
// best the model can do is to damp its motion away. Untrusted: the residuals leave most of the
// variance, and the alpha is beyond any free vibration's.
TEST(FitVerdict, ATrackThatStartsBeforeTheReleaseIsNotTrusted) {
  const double h_truth = 1.0 / 3000.0;
  const double seconds = testing::sanitized() ? 3.0 : 5.0;
  const MeasuredPath track = testing::synthetic_track(strip(16, h_truth, 2.05e11), 30.0, seconds, -0.5, 2e-4, 3);
  const FitSummary s = fit(strip(8, 1e-3, 1.9e11), track, verdict_options());
  std::printf("%s\n", s.brief_report().c_str());
  EXPECT_FALSE(s.trusted());
  EXPECT_TRUE(has(s, "poor_fit", Severity::kUntrusted));
}

TEST(Plausibility, YoungsModulusOutsideTheSolidsIsUntrusted) {
  EXPECT_FALSE(implausible_modulus(2e11, "test").has_value());
  EXPECT_FALSE(implausible_modulus(1.5e6, "test").has_value());  // a soft elastomer
  for (double e : {9.77e12 * 2, 5e5, -1.0, std::nan("")}) {
    const auto w = implausible_modulus(e, "the fit");
    ASSERT_TRUE(w.has_value()) << e;
    EXPECT_EQ(w->severity, Severity::kUntrusted);
    EXPECT_EQ(w->concerns, "youngs_modulus_pa");
    EXPECT_NE(w->text.find("the fit gave E"), std::string::npos) << w->text;
  }
}

}  // namespace
}  // namespace flexid::identify

namespace flexid::identify {
namespace {

// Rayleigh damping is linear in the motion; a clamp's friction is not. The strip's track (small
// amplitude: linear) is given a decay that is fast while the amplitude is large: its motion about
// the static sag multiplied by exp(-0.25 t) over the first 3 s, then held. The fit reports alpha with
// the caveat that the measured damping depends on the amplitude; the unmodified track has none.
TEST(FitVerdict, AmplitudeDependentDampingPutsACaveatOnAlpha) {
  // The sanitized build: 4 elements and 4 s (the check needs two amplitude bands of 8 peaks).
  ancf::BeamExperiment truth = strip(testing::sanitized() ? 4 : 8, 1e-3, 2.05e11);
  truth.structure.damping.alpha_per_s = 0.1;
  MeasuredPath track = testing::synthetic_track(truth, 100.0, testing::sanitized() ? 4.0 : 6.0, 0.0, 2e-5, 5);
  const FitSummary plain = fit(truth, track, verdict_options());
  for (const Warning& w : plain.warnings) EXPECT_NE(w.code, "amplitude_dependent_damping") << w.text;
  double mean = 0.0;
  for (double y : track.y_m) mean += y / static_cast<double>(track.size());
  for (size_t k = 0; k < track.size(); ++k)
    track.y_m[k] = mean + (track.y_m[k] - mean) * std::exp(-0.25 * std::min(track.t_s[k], 3.0));
  const FitSummary s = fit(truth, track, verdict_options());
  bool caveat = false;
  for (const Warning& w : s.warnings)
    caveat |= w.code == "amplitude_dependent_damping" && w.concerns == "alpha_per_s" &&
              w.severity == Severity::kWarning;
  EXPECT_TRUE(caveat) << s.brief_report();
}

}  // namespace
}  // namespace flexid::identify
