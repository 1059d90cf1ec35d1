// The free decays of a record (free_decays.h) on signals of known truth written here: a release from
// rest, a second pluck, a decay into the noise, and two beating modes that must stay one decay.
#include "flexid/identify/free_decays.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace flexid::identify {
namespace {

// 4 Hz, zeta 0.005, 500 samples per second, N(0, noise^2); before `release_s` the tip is held at
// the deflection the decay starts from; from `pluck_s` on a second decay of the same amplitude.
Signal record(double seconds, double release_s, double pluck_s, double zeta, double noise, unsigned seed) {
  const double fs = 500.0, w = 2 * M_PI * 4.0;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, noise);
  Signal s;
  for (long i = 0; i < static_cast<long>(seconds * fs); ++i) {
    const double t = i / fs;
    double x = 0.01;
    if (t >= release_s) {
      const double u = (t >= pluck_s ? t - pluck_s : t - release_s);
      x = 0.01 * std::exp(-zeta * w * u) * std::cos(w * u);
    }
    s.t_s.push_back(t);
    s.frame.push_back(i);
    s.value.push_back(x + g(rng));
  }
  return s;
}

TEST(FreeDecays, AReleasedRecordIsOneDecay) {
  const FreeDecays d = find_free_decays(record(6.0, 0.0, 1e9, 0.005, 1e-5, 1));
  ASSERT_EQ(d.decays.size(), 1u);
  EXPECT_EQ(d.decays[0].start, "record start");
  EXPECT_EQ(d.decays[0].end, "record end");
  EXPECT_EQ(d.decays[0].first, 0u);
  EXPECT_NEAR(d.noise_std, 1e-5, 0.2e-5);  // the second differences see the noise, not the motion
}

// Held for 0.8 s, then let go: the release is the last sample at rest, within 2 samples of 0.8 s.
TEST(FreeDecays, TheReleaseIsWhereTheRestEnds) {
  const FreeDecays d = find_free_decays(record(6.0, 0.8, 1e9, 0.005, 1e-5, 2));
  ASSERT_EQ(d.decays.size(), 1u);
  EXPECT_EQ(d.decays[0].start, "release");
  EXPECT_NEAR(d.decays[0].start_s, 0.8, 2.0 / 500);
  EXPECT_EQ(d.decays[0].end, "record end");
}

// Let go between two frames: the departure from rest grows as c (t - t_r)^2, so the last sample
// within 2 noise std of rest is up to 3.6 ms (1.8 samples) after the release here, and more at a
// higher frame rate (it does not shrink with the frame). The fitted instant is within half a sample
// of the truth (measured over these 18 records: -0.38 to +0.29 samples; the line goes through 3 to
// 5 noisy samples), and the decay's first sample is the first at or after it.
TEST(FreeDecays, TheReleaseInstantIsFoundBetweenFrames) {
  const double frame = 1.0 / 500;
  double worst = 0.0;
  for (unsigned seed = 10; seed < 16; ++seed)
    for (const double offset : {0.0, 0.3, 0.7}) {
      const double release = 0.8 + offset * frame;
      const FreeDecays d = find_free_decays(record(4.0, release, 1e9, 0.005, 2e-5, seed));
      ASSERT_EQ(d.decays.size(), 1u);
      ASSERT_EQ(d.decays[0].start, "release");
      worst = std::max(worst, std::abs(d.decays[0].start_s - release) / frame);
      const size_t first = d.decays[0].first;
      EXPECT_GE(first * frame, d.decays[0].start_s - 1e-12);
      EXPECT_LT((first - 1) * frame, d.decays[0].start_s);
    }
  EXPECT_LT(worst, 0.5);
}

// A second pluck at 4 s ends the first decay there (within one period) and starts another within
// two periods of it.
TEST(FreeDecays, ASecondPluckEndsTheFirstDecay) {
  const FreeDecays d = find_free_decays(record(9.0, 0.0, 4.0, 0.02, 1e-5, 3));
  ASSERT_EQ(d.decays.size(), 2u);
  EXPECT_EQ(d.decays[0].end, "another event");
  EXPECT_NEAR(d.decays[0].end_s, 4.0, 0.25);
  EXPECT_EQ(d.decays[1].start, "after an event");
  EXPECT_NEAR(d.decays[1].start_s, 4.0, 0.5);
  EXPECT_EQ(d.longest(), 1u);
}

// zeta 0.03 from 10 mm in 0.1 mm noise: the amplitude reaches 5 noise std (0.5 mm) at
// t = ln(20) / (zeta omega) = 3.97 s; the decay ends there (within 2 periods).
TEST(FreeDecays, ADecayEndsInTheNoise) {
  const FreeDecays d = find_free_decays(record(8.0, 0.0, 1e9, 0.03, 1e-4, 4));
  ASSERT_EQ(d.decays.size(), 1u);
  EXPECT_EQ(d.decays[0].end, "noise floor");
  EXPECT_NEAR(d.decays[0].end_s, std::log(20.0) / (0.03 * 2 * M_PI * 4.0), 0.5);
}

// Two modes 4 and 5.3 Hz, the second 0.35 of the first: the envelope beats by a factor
// 1.35 / 0.65 = 2.1, below the event growth of 2.5: one decay.
TEST(FreeDecays, BeatingModesAreOneDecay) {
  Signal s;
  for (long i = 0; i < 3000; ++i) {
    const double t = i / 500.0;
    s.t_s.push_back(t);
    s.frame.push_back(i);
    s.value.push_back(0.01 * std::exp(-0.1 * t) * (std::cos(2 * M_PI * 4.0 * t) + 0.35 * std::cos(2 * M_PI * 5.3 * t)));
  }
  const FreeDecays d = find_free_decays(s);
  ASSERT_EQ(d.decays.size(), 1u);
  EXPECT_EQ(d.decays[0].end, "record end");
}

}  // namespace
}  // namespace flexid::identify

namespace flexid::identify {
namespace {

// Held for 3 s, then only 2 periods of motion (fewer than min_cycles): no decay is long enough, and
// the short one is still given rather than the whole record with its hold.
TEST(FreeDecays, AShortMotionAfterAHoldIsStillTheDecay) {
  const FreeDecays d = find_free_decays(record(3.5, 3.0, 1e9, 0.005, 1e-5, 5));
  ASSERT_EQ(d.decays.size(), 1u);
  EXPECT_EQ(d.decays[0].start, "release");
  EXPECT_NEAR(d.decays[0].start_s, 3.0, 2.0 / 500);
}

}  // namespace
}  // namespace flexid::identify
