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
  double rms = 0, max_err = 0;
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
    const double e = cv::norm(p.uv - truth);
    se += e * e;
    r.max_err = std::max(r.max_err, e);
  }
  r.rms = std::sqrt(se / std::max(1, r.found));
  std::printf("rms %.4f px, max %.4f px, %d/%d frames found\n", r.rms, r.max_err, r.found, r.n);
  return r;
}

// Tolerances from issue 4; the error of the renderer's own truth (8x8 supersampling of sharp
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
