// Repeated frames: a camera or encoder that duplicated frames (each in place of the next one). Footage
// rendered with the duplicates written into it; `flexid track` flags exactly them (column repeated), and
// `flexid identify` on that track finds the clean track's f1 and zeta, which taking the stale samples
// as real does not.
#include "flexid/tracker/repeated_frames.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../cli_fixture.h"
#include "flexid/tracker/footage.h"
#include "flexid/tracker/video_writer.h"
#include "hard_footage_test.h"
#include "test_scene.h"

namespace flexid::tracker {
namespace {

using flexid::testing::read_csv;

/// 25 Hz at 500 fps (20 frames per period), zeta 0.00995 (decay 320 frames), 40 px along u.
test::HardScene decay_scene() {
  test::HardScene s;
  s.path.au = 40.0;
  s.path.av = 0.0;
  s.path.period_frames = 20.0;
  s.path.decay_frames = 320.0;
  s.path.phase = 0.0;
  s.exposure = 0.2;
  s.subframes = 4;
  s.render.read_noise = 0.01;
  return s;
}

/// The duplicated frames: k = 9 + 13 j + (j mod 3), each showing frame k - 1 again (46 of 600).
std::set<int> duplicates(int n) {
  std::set<int> d;
  for (int j = 0; 9 + 13 * j + j % 3 < n; ++j) d.insert(9 + 13 * j + j % 3);
  return d;
}

class RepeatedFramesTest : public flexid::testing::CliTest {
 protected:
  RepeatedFramesTest() : CliTest("flexid_repeated") {}
  /// Writes the footage (dup: with the duplicates) and returns its path.
  std::string footage(const std::string& name, int n, bool dup) const {
    const test::HardScene s = decay_scene();
    const FrameRenderer r(s.render);
    const std::set<int> d = duplicates(n);
    FootageWriter w(p(name), s.fps, s.render.size, 8);
    cv::Mat prev;
    for (int k = 0; k < n; ++k) {
      cv::Point2d truth;
      cv::Mat f = test::render_hard(r, s, k, &truth);
      if (dup && d.count(k)) f = prev;
      w.write(f);
      prev = f;
    }
    w.commit();
    return p(name);
  }
  nlohmann::json identify(const std::string& track) const {
    const flexid::testing::Outcome o = run("identify " + track + " --signal u_px -o " + track + ".json");
    EXPECT_EQ(o.code, 0) << o.err;
    std::ifstream in(track + ".json");
    return nlohmann::json::parse(in);
  }
};

/// The column repeated, with every cell of the track set to 0 (the stale samples taken as real).
void clear_repeated(const std::string& from, const std::string& to) {
  std::ifstream in(from);
  std::ofstream out(to);
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (!header) line = line.substr(0, line.rfind(',')) + ",0";
    header = false;
    out << line << "\n";
  }
}

TEST_F(RepeatedFramesTest, FlaggedExactlyAndLeftOutByIdentify) {
  const int n = test::frames(600, 300);
  const std::set<int> d = duplicates(n);
  ASSERT_EQ(run("track " + footage("clean.avi", n, false) + " -o " + p("clean.csv")).code, 0);
  const flexid::testing::Outcome o = run("track " + footage("dup.avi", n, true) + " -o " + p("dup.csv"));
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.err.find(std::to_string(d.size()) + " frame(s) repeat the previous one"), std::string::npos) << o.err;
  const auto clean = read_csv(p("clean.csv")), dup = read_csv(p("dup.csv"));
  ASSERT_EQ(dup.size(), static_cast<size_t>(n) + 1);
  ASSERT_EQ(dup[0].back(), "repeated");
  std::set<int> flagged, flagged_clean;
  for (int k = 0; k < n; ++k) {
    if (dup[static_cast<size_t>(k) + 1].back() == "1") flagged.insert(k);
    if (clean[static_cast<size_t>(k) + 1].back() == "1") flagged_clean.insert(k);
    EXPECT_NE(dup[static_cast<size_t>(k) + 1][6], "0") << "frame " << k << " lost";
  }
  EXPECT_EQ(flagged, d);
  EXPECT_TRUE(flagged_clean.empty());

  clear_repeated(p("dup.csv"), p("stale.csv"));
  const nlohmann::json a = identify(p("clean.csv")), b = identify(p("dup.csv")), c = identify(p("stale.csv"));
  const auto f1 = [](const nlohmann::json& j) { return j["modes"][0]["f_hz"].get<double>(); };
  const auto z1 = [](const nlohmann::json& j) { return j["modes"][0]["zeta"].get<double>(); };
  // The truth: f_d = 500 / 20 = 25 Hz, sigma = 500 / 320 1/s, f = sqrt(w_d^2 + sigma^2) / 2 pi.
  const double sigma = 500.0 / 320.0, wd = 2 * M_PI * 25.0, wn = std::hypot(wd, sigma);
  std::printf("f1: truth %.7f, clean %.7f, flagged %.7f, stale taken as real %.7f Hz\n", wn / (2 * M_PI), f1(a), f1(b), f1(c));
  std::printf("zeta: truth %.8f, clean %.8f, flagged %.8f, stale taken as real %.8f\n", sigma / wn, z1(a), z1(b), z1(c));
  EXPECT_EQ(b["gaps"]["repeated_frames"].get<int>(), static_cast<int>(d.size()));
  // The clean track against the truth: noise 1 % of full scale gives ~1e-5 Hz and ~1e-6 in zeta.
  EXPECT_NEAR(f1(a), wn / (2 * M_PI), 1e-4);
  EXPECT_NEAR(z1(a), sigma / wn, 1e-5);
  // Flagged: the clean track's samples less the duplicated frames (measured: 1.3e-6 Hz, 1.2e-7 in
  // zeta; bounds 2e-5 Hz, 2e-6). Taken as real, the stale samples lag the motion by a frame: measured
  // -4.1e-4 Hz and -5.3e-5 in zeta (-0.5 %), at least 5 and 10 times the flagged bounds.
  EXPECT_NEAR(f1(b), f1(a), 2e-5);
  EXPECT_NEAR(z1(b), z1(a), 2e-6);
  EXPECT_GT(std::abs(f1(c) - f1(a)), 1e-4);
  EXPECT_GT(std::abs(z1(c) - z1(a)), 2e-5);
}

}  // namespace
}  // namespace flexid::tracker

namespace flexid::tracker {
namespace {

/// The nearly-repeated rule on frames of known noise, 8-bit colour and 12-bit grey in 16-bit words:
/// frames of their own differ by |N(0, 2 sqrt 2)| levels, 2.26 on average, so the bound is 0.34; a
/// copy plus noise of sigma 0.25 level (mean difference under 0.2) is nearly repeated, one plus 0.6
/// (0.42-0.48, the 8-bit one rounded) is not. Every 16th row of 560 or 160: 10 000-67 000 samples,
/// so the means are known to about 1 %. Where 12-bit frames of their own differ by under one level
/// (noise 0.5), a copy plus noise 0.05 is not nearly repeated: the rule is off.
TEST(RepeatedFrames, NearRuleOnFramesOfKnownNoise) {
  for (const auto& [type, bits, rows, cols] : {std::tuple{CV_8UC3, 8, 560, 640}, std::tuple{CV_16UC1, 12, 160, 512}}) {
    const double level = (std::ldexp(1.0, bits) - 1.0) / 255.0;
    cv::RNG rng(5);
    auto noisy = [&](const cv::Mat* base, double sigma) {
      cv::Mat f(rows, cols, CV_MAKETYPE(CV_32F, CV_MAT_CN(type))), out;
      rng.fill(f, cv::RNG::NORMAL, 0.0, sigma * level);
      if (base) {
        cv::Mat b;
        base->convertTo(b, f.type());
        f += b;
      } else {
        f += cv::Scalar::all(128.0 * level);
      }
      f.convertTo(out, type);
      return out;
    };
    RepeatedFrames r(bits);
    cv::Mat f;
    for (int k = 0; k < 20; ++k) {
      f = noisy(nullptr, 2.0);
      EXPECT_FALSE(r.next(f)) << bits << " bit, frame " << k;
    }
    const cv::Mat near = noisy(&f, 0.25);
    EXPECT_TRUE(r.next(near)) << bits << " bit";
    EXPECT_FALSE(r.next(noisy(&near, 0.6))) << bits << " bit";
    if (bits == 8) continue;  // below, a copy of an 8-bit frame would round to an exact repeat
    // Frames of their own that differ by 0.56 levels on average, under one: equality alone judges.
    RepeatedFrames quiet(bits);
    for (int k = 0; k < 20; ++k) {
      f = noisy(nullptr, 0.5);
      EXPECT_FALSE(quiet.next(f)) << bits << " bit, quiet frame " << k;
    }
    EXPECT_FALSE(quiet.next(noisy(&f, 0.05))) << bits << " bit";
  }
}

/// H.264 (crf 23) codes a duplicate again: nearly, not exactly, the previous frame. RepeatedFrames on
/// the decoded frames against the known duplicates, at two noise levels.
TEST_F(RepeatedFramesTest, NearlyRepeatedH264Frames) {
  const int n = test::frames(300, 150);
  const std::set<int> d = duplicates(n);
  for (double noise : {0.01, 0.03}) {
    test::HardScene s = decay_scene();
    s.render.read_noise = noise;
    const FrameRenderer r(s.render);
    {
      FootageWriter w(p("dup.mp4"), s.fps, s.render.size, 8);
      cv::Mat prev;
      for (int k = 0; k < n; ++k) {
        cv::Point2d truth;
        cv::Mat f = test::render_hard(r, s, k, &truth);
        if (d.count(k)) f = prev;
        w.write(f);
        prev = f;
      }
      w.commit();
    }
    auto reader = open_footage(p("dup.mp4"));
    RepeatedFrames rep;
    cv::Mat f;
    int hits = 0, false_alarms = 0;
    for (int k = 0; reader->read(f); ++k) {
      const bool flagged = rep.next(f.clone());  // the reader reuses its buffer
      hits += flagged && d.count(k);
      false_alarms += flagged && !d.count(k);
    }
    std::printf("H.264, noise %.2f: %d of %zu duplicates flagged, %d other frames flagged\n", noise, hits, d.size(), false_alarms);
    // Measured (300 frames): 23 of 23 and 1 other at noise 0.01; 18 of 23 and none at 0.03 (the codec
    // codes the duplicate's noise again, 0.07-0.3 grey levels against 2 between frames of their own).
    EXPECT_GE(hits, static_cast<int>(0.75 * static_cast<double>(d.size())));
    EXPECT_LE(false_alarms, 1);
  }
}

}  // namespace
}  // namespace flexid::tracker
