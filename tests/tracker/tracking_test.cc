// Sub-pixel accuracy, loss and re-acquisition, distractors, pixel locking and the patch tracker, on
// footage rendered here (test_scene.h) with analytic truth.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "flexid/tracker/target.h"
#include "flexid/tracker/tracker.h"
#include "test_scene.h"

namespace flexid::tracker {
namespace {

using test::DampedPath;
using test::DiskRing;
using test::Illumination;
using test::Scene;

struct Conditions {
  double noise = 0.0;
  int blur_samples = 1;       // time samples over the exposure (1: no motion blur)
  double exposure = 0.0;      // fraction of the frame interval the shutter is open
  double flicker = 0.0;       // relative gain amplitude between frames
  double gradient = 0.0;      // relative illumination gradient per px
  int type = CV_8U;
};

struct Result {
  double rms = 0, max_err = 0, qmin = 1;
  int found = 0, n = 0;
};

/// Renders `n` frames of the damped path under `c` and tracks them from an automatic detection.
Result run(const Conditions& c, int n, unsigned seed = 1) {
  const DampedPath path;
  const DiskRing target;
  cv::RNG rng(seed);
  Result r;
  r.n = n;
  double se = 0;
  std::optional<TargetTracker> tracker;
  for (int i = 0; i < n; ++i) {
    Scene s(128, 96, target.background);
    cv::Point2d truth(0, 0);
    cv::Mat1f acc(96, 128, 0.0f);
    for (int k = 0; k < c.blur_samples; ++k) {
      const double t = i + (c.blur_samples > 1 ? c.exposure * ((k + 0.5) / c.blur_samples - 0.5) : 0.0);
      Scene sk(128, 96, target.background);
      sk.disk_ring(path.at(t), target, c.blur_samples > 1 ? 4 : 8);
      acc += sk.image();
      truth += path.at(t);
    }
    truth *= 1.0 / c.blur_samples;
    acc *= 1.0 / c.blur_samples;
    Illumination light;
    light.gain = 1.0 + c.flicker * std::sin(1.7 * i) ;
    light.gradient = c.gradient;
    const cv::Mat frame = test::expose(acc, light, c.noise, rng, c.type);
    if (!tracker) {
      DetectOptions o;
      const auto d = detect_targets(frame, o);
      if (d.empty()) {
        ADD_FAILURE() << "no target detected in the first frame";
        return r;
      }
      tracker.emplace(d[0]);
    }
    const TrackPoint p = tracker->track(frame);
    if (!p.found) continue;
    ++r.found;
    r.qmin = std::min(r.qmin, p.quality);
    const double e = cv::norm(p.uv - truth);
    se += e * e;
    r.max_err = std::max(r.max_err, e);
  }
  r.rms = std::sqrt(se / std::max(1, r.found));
  std::printf("rms %.4f px, max %.4f px, %d/%d frames found, lowest quality %.3f\n", r.rms, r.max_err, r.found, r.n, r.qmin);
  return r;
}

// Tolerances; the error of the renderer's own truth (8x8 supersampling of sharp
// edges) is below 0.003 px, so these bound the tracker.
TEST(TargetTracking, CleanFootageWithin002px) {
  const Result r = run({}, test::frames(1000, 200));
  EXPECT_EQ(r.found, r.n);
  EXPECT_LE(r.rms, 0.02);
}

TEST(TargetTracking, Noise2Within005px) {
  Conditions c;
  c.noise = 2.0;
  const Result r = run(c, test::frames(1000, 200));
  EXPECT_EQ(r.found, r.n);
  EXPECT_LE(r.rms, 0.05);
}

TEST(TargetTracking, Noise8BlurFlickerUnevenLightWithin015px) {
  Conditions c;
  c.noise = 8.0;
  c.blur_samples = 6;
  c.exposure = 0.5;     // up to 1.9 px of blur along the path at the fastest
  c.flicker = 0.1;      // +-10 % gain between frames
  c.gradient = 2.0e-3;  // 25 % brighter at the right edge than at the left
  const Result r = run(c, test::frames(1000, 150));
  EXPECT_EQ(r.found, r.n);
  EXPECT_LE(r.rms, 0.15);
}

TEST(TargetTracking, SixteenBitFootageKeepsItsPrecision) {
  Conditions c;
  c.type = CV_16U;
  const Result r = run(c, test::frames(300, 60));
  EXPECT_EQ(r.found, r.n);
  EXPECT_LE(r.rms, 0.02);
}

}  // namespace
}  // namespace flexid::tracker

namespace flexid::tracker {
namespace {

/// Six frames where a background-coloured card hides the target: quality 0 exactly there, the track
/// found again right after, and a static bright disk (no ring, larger) and a bright square beside
/// the path never take the track, not even while the target is hidden next to them.
TEST(TargetTracking, OcclusionIsReportedAndDistractorsNeverCaptureTheTrack) {
  DampedPath path;
  path.centre = {80, 60};
  path.decay_frames = 1e9;
  const DiskRing target;
  const cv::Point2d bolt(133, 60), glint(25, 25);
  cv::RNG rng(7);
  const int n = test::frames(400, 120), hide_from = 24;  // frame 24 of a 50-frame period: near the bolt
  std::optional<TargetTracker> tracker;
  int lost_outside = 0, found_inside = 0, wrong = 0;
  for (int i = 0; i < n; ++i) {
    Scene s(200, 120, target.background);
    s.dot(bolt, 9.0, 250.0);
    s.square(glint, 7.0, 250.0);
    const cv::Point2d truth = path.at(i + 25);
    s.disk_ring(truth, target);
    const bool hidden = i >= hide_from && i < hide_from + 6;
    if (hidden) s.square(truth, target.r2 + 2.0, target.background);
    const cv::Mat frame = test::expose(s.image(), {}, 2.0, rng);
    if (!tracker) {
      const auto d = detect_targets(frame, {});
      ASSERT_EQ(d.size(), 1u);
      EXPECT_LT(cv::norm(d[0].centre - truth), 0.1) << "the ringed target, not the brighter distractors";
      EXPECT_TRUE(d[0].model.ring);
      tracker.emplace(d[0]);
    }
    const TrackPoint p = tracker->track(frame);
    if (hidden) {
      if (p.found) ++found_inside;
      EXPECT_EQ(p.quality, 0.0);
    } else if (!p.found) {
      ++lost_outside;
    }
    if (p.found && cv::norm(p.uv - truth) > 0.2) ++wrong;
  }
  EXPECT_EQ(found_inside, 0);
  EXPECT_EQ(lost_outside, 0) << "re-acquired at the first visible frame";
  EXPECT_EQ(wrong, 0) << "no found point away from the target";
}

/// The pixel-locking test: on a slow drift over 3 px the fractional parts of the estimates
/// are spread evenly over ten bins. chi^2 with 9 degrees of freedom below 27.9 (p = 0.001 for a
/// uniform sample); the bias per truth-fraction bin is printed and bounded by 0.01 px.
TEST(TargetTracking, NoPixelLockingOnASlowDrift) {
  const DiskRing target;
  cv::RNG rng(3);
  const int n = test::frames(1000, 200);
  std::optional<TargetTracker> tracker;
  std::vector<int> hist(10, 0);
  std::vector<double> bias(10, 0.0), cnt(10, 0.0);
  for (int i = 0; i < n; ++i) {
    const cv::Point2d truth(40.0 + 3.0 * i / n, 30.0 + 0.37 * i / n);
    Scene s(80, 60, target.background);
    s.disk_ring(truth, target);
    const cv::Mat frame = test::expose(s.image(), {}, 0.0, rng);
    if (!tracker) tracker.emplace(detect_targets(frame, {}).at(0));
    const TrackPoint p = tracker->track(frame);
    ASSERT_TRUE(p.found);
    const double fe = p.uv.x - std::floor(p.uv.x), ft = truth.x - std::floor(truth.x);
    ++hist[std::min(9, static_cast<int>(fe * 10))];
    const int b = std::min(9, static_cast<int>(ft * 10));
    bias[b] += p.uv.x - truth.x, cnt[b] += 1;
  }
  double chi2 = 0, worst = 0;
  const double e = n / 10.0;
  for (int b = 0; b < 10; ++b) {
    chi2 += (hist[b] - e) * (hist[b] - e) / e;
    const double m = bias[b] / std::max(1.0, cnt[b]);
    worst = std::max(worst, std::abs(m));
    std::printf("fraction %.1f-%.1f: %4d estimates, mean error %+.4f px\n", b / 10.0, (b + 1) / 10.0, hist[b], m);
  }
  std::printf("chi2 %.2f, worst bias %.4f px\n", chi2, worst);
  EXPECT_LT(chi2, 27.9);
  EXPECT_LT(worst, 0.01);
}

/// The other polarity: a dark dot on a light background, found automatically.
TEST(TargetTracking, DarkDotOnLightBackground) {
  const DampedPath path;
  cv::RNG rng(5);
  const int n = test::frames(300, 60);
  std::optional<TargetTracker> tracker;
  double se = 0;
  for (int i = 0; i < n; ++i) {
    Scene s(128, 96, 200.0);
    s.dot(path.at(i), 5.0, 30.0);
    const cv::Mat frame = test::expose(s.image(), {}, 2.0, rng);
    if (!tracker) {
      const auto d = detect_targets(frame, {});
      ASSERT_EQ(d.size(), 1u);
      EXPECT_EQ(d[0].model.polarity, Polarity::dark);
      EXPECT_FALSE(d[0].model.ring);
      tracker.emplace(d[0]);
    }
    const TrackPoint p = tracker->track(frame);
    ASSERT_TRUE(p.found) << "frame " << i;
    se += std::pow(cv::norm(p.uv - path.at(i)), 2);
  }
  const double rms = std::sqrt(se / n);
  std::printf("dark dot rms %.4f px\n", rms);
  EXPECT_LE(rms, 0.05);  // the noise-2 tolerance
}

/// Two targets along the beam: both found, sorted by u, followed independently.
TEST(TargetTracking, TwoTargetsAtOnce) {
  cv::RNG rng(11);
  const DiskRing target;
  std::vector<TargetTracker> trackers;
  const int n = test::frames(200, 40);
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    const cv::Point2d a(50 + 5 * std::sin(i / 9.0), 60 + 3 * std::cos(i / 7.0)), b(150 + 12 * std::sin(i / 9.0), 55 + 8 * std::cos(i / 7.0));
    Scene s(200, 120, target.background);
    s.disk_ring(b, target);
    s.disk_ring(a, target);
    const cv::Mat frame = test::expose(s.image(), {}, 2.0, rng);
    if (trackers.empty()) {
      DetectOptions o;
      o.count = 2;
      const auto d = detect_targets(frame, o);
      ASSERT_EQ(d.size(), 2u);
      EXPECT_LT(d[0].centre.x, d[1].centre.x);
      for (const auto& x : d) trackers.emplace_back(x);
    }
    const TrackPoint pa = trackers[0].track(frame), pb = trackers[1].track(frame);
    ASSERT_TRUE(pa.found && pb.found);
    worst = std::max({worst, cv::norm(pa.uv - a), cv::norm(pb.uv - b)});
  }
  EXPECT_LT(worst, 0.1);  // a few noise-2 standard deviations (0.01 px each)
}

/// A seed picks the target next to it even when another ranks higher elsewhere; a ROI excludes.
TEST(TargetTracking, SeedAndRoiChooseTheTarget) {
  const DiskRing target;
  Scene s(200, 120, target.background);
  s.disk_ring({50.3, 60.2}, target);
  s.disk_ring({150.6, 40.1}, target);
  cv::RNG rng(1);
  const cv::Mat frame = test::expose(s.image(), {}, 1.0, rng);
  DetectOptions o;
  o.seeds = {{148, 42}};
  auto d = detect_targets(frame, o);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_LT(cv::norm(d[0].centre - cv::Point2d(150.6, 40.1)), 0.05);
  o.seeds.clear();
  o.roi = cv::Rect(0, 0, 100, 120);
  d = detect_targets(frame, o);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_LT(cv::norm(d[0].centre - cv::Point2d(50.3, 60.2)), 0.05);
}

/// --method template: a texture of plane waves (area-averaged exactly: a wave's pixel average is
/// the wave times sinc(fx) sinc(fy)) translating on the damped path. The patch tracker follows the
/// seed point to 0.03 px RMS (bilinear resampling of waves up to 0.12 cycles/px).
TEST(PatchTracking, FollowsAnUntargetedTextureSubPixel) {
  struct Wave {
    double fx, fy, phase, amp;
  };
  cv::RNG rng(21);
  std::vector<Wave> waves;
  for (int k = 0; k < 24; ++k)
    waves.push_back({rng.uniform(-0.12, 0.12), rng.uniform(-0.12, 0.12), rng.uniform(0.0, 2 * M_PI), rng.uniform(5.0, 15.0)});
  auto sinc = [](double x) { return std::abs(x) < 1e-12 ? 1.0 : std::sin(M_PI * x) / (M_PI * x); };
  DampedPath path;
  path.amplitude_u = 10, path.amplitude_v = 6;
  const cv::Point2d seed(60.0, 45.0);
  const int n = test::frames(500, 80);
  std::optional<PatchTracker> tracker;
  double se = 0;
  for (int i = 0; i < n; ++i) {
    const cv::Point2d shift = path.at(i) - path.at(0);
    cv::Mat1f img(96, 128, 120.0f);
    std::vector<double> cx(img.cols), sx(img.cols);
    for (const Wave& w : waves) {  // cos(a + b) = cos a cos b - sin a sin b, separably
      const double a = w.amp * sinc(w.fx) * sinc(w.fy);
      for (int x = 0; x < img.cols; ++x) {
        const double ph = 2 * M_PI * w.fx * (x - shift.x);
        cx[x] = a * std::cos(ph), sx[x] = a * std::sin(ph);
      }
      for (int y = 0; y < img.rows; ++y) {
        const double ph = 2 * M_PI * w.fy * (y - shift.y) + w.phase, cy = std::cos(ph), sy = std::sin(ph);
        float* row = img[y];
        for (int x = 0; x < img.cols; ++x) row[x] += static_cast<float>(cx[x] * cy - sx[x] * sy);
      }
    }
    const cv::Mat frame = test::expose(img, {}, 1.0, rng);
    if (!tracker) tracker.emplace(frame, seed, 21);
    const TrackPoint p = tracker->track(frame);
    ASSERT_TRUE(p.found) << "frame " << i;
    se += std::pow(cv::norm(p.uv - (seed + shift)), 2);
  }
  const double rms = std::sqrt(se / n);
  std::printf("patch tracker rms %.4f px\n", rms);
  EXPECT_LE(rms, 0.03);
}

}  // namespace
}  // namespace flexid::tracker

namespace flexid::tracker {
namespace {

/// Colour frames (as `flexid track` gets video: BGR, converted to grey only where the tracker looks)
/// track exactly like their grey originals (B = G = R: the float conversion returns the same level).
TEST(TargetTracking, ColourFramesTrackLikeGrey) {
  const DampedPath path;
  cv::RNG rng(9);
  std::optional<TargetTracker> grey, colour;
  for (int i = 0; i < 50; ++i) {
    Scene s(128, 96, 120.0);
    s.disk_ring(path.at(i), {});
    const cv::Mat g = test::expose(s.image(), {}, 2.0, rng);
    cv::Mat bgr;
    cv::cvtColor(g, bgr, cv::COLOR_GRAY2BGR);
    if (!grey) {
      grey.emplace(detect_targets(g, {}).at(0));
      colour.emplace(detect_targets(bgr, {}).at(0));
    }
    const TrackPoint a = grey->track(g), b = colour->track(bgr);
    ASSERT_TRUE(a.found && b.found);
    EXPECT_LT(cv::norm(a.uv - b.uv), 1e-4);
    EXPECT_NEAR(a.quality, b.quality, 1e-4);
  }
}

}  // namespace
}  // namespace flexid::tracker

namespace flexid::tracker {
namespace {

/// The target swings out of the image and back: lost (quality 0) while its disk is cut by the edge,
/// never a point elsewhere, and found again within 5 frames of being whole in the image again (the
/// whole-frame search runs every 5th lost frame).
TEST(TargetTracking, LeavesTheImageAndIsReacquired) {
  DampedPath path;
  path.centre = {70, 48};  // u from 10 to 130 in a 128-px-wide image: out on the right, cut on the left
  path.amplitude_u = 60;
  path.amplitude_v = 5;
  path.period_frames = 80;
  path.decay_frames = 1e9;
  const DiskRing target;
  cv::RNG rng(13);
  std::optional<TargetTracker> tracker;
  int inside_since = 0, late = 0, wrong = 0, lost_cut = 0, cut = 0;
  for (int i = 0; i < test::frames(320, 160); ++i) {
    const cv::Point2d truth = path.at(i + 20);
    Scene s(128, 96, target.background);
    s.disk_ring(truth, target);
    const cv::Mat frame = test::expose(s.image(), {}, 2.0, rng);
    if (!tracker) tracker.emplace(detect_targets(frame, {}).at(0));
    const TrackPoint p = tracker->track(frame);
    const bool whole = truth.x - target.r2 - 3 > 0 && truth.x + target.r2 + 3 < 127;
    inside_since = whole ? inside_since + 1 : 0;
    if (truth.x + target.r1 > 127.5) ++cut, lost_cut += !p.found;  // the disk itself leaves on the right
    if (inside_since > 5 && !p.found) ++late;
    if (p.found && cv::norm(p.uv - truth) > 0.1) ++wrong;
  }
  EXPECT_GT(cut, 20);
  EXPECT_EQ(lost_cut, cut);
  EXPECT_EQ(late, 0);
  EXPECT_EQ(wrong, 0);
}

}  // namespace
}  // namespace flexid::tracker

namespace flexid::tracker {
namespace {

/// Continuity: a second, identical but static target far from the path is never taken while the
/// real one is hidden for 30 frames (long enough for the whole-frame search); the real one is
/// found again when it reappears.
TEST(TargetTracking, StaticLookAlikeFarAwayNeverTakesTheTrack) {
  const DiskRing target;
  cv::RNG rng(17);
  std::optional<TargetTracker> tracker;
  const cv::Point2d twin(170, 25);
  int wrong = 0, found_after = 0;
  for (int i = 0; i < 80; ++i) {
    const cv::Point2d truth(50 + 8 * std::sin(i / 6.0), 60 + 3 * std::cos(i / 6.0));
    Scene s(200, 100, target.background);
    s.disk_ring(truth, target);
    s.disk_ring(twin, target);
    if (i >= 20 && i < 50) s.square(truth, target.r2 + 2, target.background);
    const cv::Mat frame = test::expose(s.image(), {}, 2.0, rng);
    if (!tracker) {
      DetectOptions o;
      o.seeds = {{50, 63}};
      tracker.emplace(detect_targets(frame, o).at(0));
    }
    const TrackPoint p = tracker->track(frame);
    if (p.found && cv::norm(p.uv - truth) > 0.1) ++wrong;
    if (i >= 55 && p.found) ++found_after;
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(found_after, 25);
}

}  // namespace
}  // namespace flexid::tracker
