// Tracking footage as it comes: fast swings (>= 20 px per frame) with the blur their exposure gives,
// 30 fps, and the hard conditions (read noise 3 % of full scale, a 3-px blur streak, 5 % flicker, a
// dark blob beside the path, H.264 at crf 23). Rendered by tracker/render.h; truth from the path.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "flexid/tracker/target.h"
#include "flexid/tracker/track_footage.h"
#include "flexid/tracker/tracker.h"
#include "flexid/tracker/video_writer.h"
#include "../cli_fixture.h"
#include "hard_footage_test.h"
#include "test_scene.h"

namespace fs = std::filesystem;

namespace flexid::tracker {
namespace {

using test::HardScene;

struct Outcome {
  double rms = 0, worst = 0, peak_speed = 0;
  int found = 0, n = 0, wrong = 0;
  double worst_cv_miss = 0;  ///< the largest constant-velocity prediction error beyond the old window [px]
};

/// Renders n frames of `s` and follows them with `method` (target: detected in frame 0; patch: a
/// 25-px patch at the first truth). wrong = found frames more than 1 px from the truth.
Outcome follow(const HardScene& s, int n, TrackingMethod method) {
  const FrameRenderer r(s.render);
  std::optional<TargetTracker> target;
  std::optional<PatchTracker> patch;
  Outcome o;
  o.n = n;
  double se = 0;
  std::vector<cv::Point2d> truth(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    const cv::Mat f = test::render_hard(r, s, k, &truth[static_cast<size_t>(k)]);
    if (k == 0) {
      if (method == TrackingMethod::patch) {
        patch.emplace(f, truth[0], 25);
      } else {
        const auto d = detect_targets(f, {});
        if (d.empty()) {
          ADD_FAILURE() << "no target in frame 0";
          return o;
        }
        target.emplace(d[0]);
      }
    }
    const TrackPoint p = target ? target->track(f) : patch->track(f);
    if (k >= 1) {  // how far the old constant-velocity prediction was off, beyond its search radius
      const cv::Point2d v = k >= 2 ? truth[k - 1] - truth[k - 2] : cv::Point2d(0, 0);
      const double miss = cv::norm(truth[k - 1] + v - truth[k]) - (3.0 + 1.5 * cv::norm(v));
      o.worst_cv_miss = std::max(o.worst_cv_miss, miss);
    }
    if (k >= 1) o.peak_speed = std::max(o.peak_speed, cv::norm(truth[k] - truth[k - 1]));
    if (!p.found) {
      std::printf("lost frame %d, truth (%.1f, %.1f)\n", k, truth[static_cast<size_t>(k)].x, truth[static_cast<size_t>(k)].y);
      continue;
    }
    ++o.found;
    const double e = cv::norm(p.uv - truth[static_cast<size_t>(k)]);
    if (e > 1.0) ++o.wrong;
    se += e * e;
    o.worst = std::max(o.worst, e);
  }
  o.rms = std::sqrt(se / std::max(1, o.found));
  std::printf("%d/%d found, %d wrong, rms %.4f px, worst %.4f px, peak speed %.1f px/frame, old window missed by up to %.1f px\n",
              o.found, o.n, o.wrong, o.rms, o.worst, o.peak_speed, o.worst_cv_miss);
  return o;
}

TEST(HardFootage, FastBlurredSwingIsKeptByTheTargetTracker) {
  HardScene s;  // 60 px amplitude, 16-frame period: 24 px/frame at the centre, 9 px/frame^2 at the ends
  const Outcome o = follow(s, test::frames(160, 40), TrackingMethod::target);
  EXPECT_GE(o.peak_speed, 20.0);
  EXPECT_GT(o.worst_cv_miss, 2.0) << "the path must defeat the old constant-velocity window";
  EXPECT_EQ(o.found, o.n);
  EXPECT_EQ(o.wrong, 0);
  EXPECT_LE(o.rms, 0.1);  // measured 0.034 (6-px streaks; noise 0.5 % of full scale)
}

TEST(HardFootage, FastBlurredSwingIsKeptByThePatchTracker) {
  HardScene s;
  const Outcome o = follow(s, test::frames(160, 40), TrackingMethod::patch);
  EXPECT_GE(o.peak_speed, 20.0);
  EXPECT_EQ(o.found, o.n);
  EXPECT_EQ(o.wrong, 0);
  EXPECT_LE(o.rms, 0.1);  // measured 0.018: the 25-px patch holds the whole blurred target
}

/// 30 fps: a beam at 3 Hz swings 10 frames per period; the shutter open half the frame (1/60 s),
/// an 11-px streak at the fastest.
TEST(HardFootage, ThirtyFpsWithBlur) {
  HardScene s;
  s.fps = 30.0;
  s.path.au = 36.0;
  s.path.period_frames = 10.0;
  s.path.decay_frames = 300.0;
  s.path.phase = 0.0;  // the first frame at a turning point, where the target is sharp enough to be found
  s.exposure = 0.5;
  s.subframes = 24;
  s.render.flicker_amplitude = 0.05;
  const Outcome o = follow(s, test::frames(120, 36), TrackingMethod::target);
  EXPECT_GE(o.peak_speed, 20.0);
  EXPECT_EQ(o.found, o.n);
  EXPECT_EQ(o.wrong, 0);
  EXPECT_LE(o.rms, 0.2);  // measured 0.143: the centroid window (7.5 px) cuts the 11-px streak, curved by the swing
}

class HardFootageFile : public flexid::testing::CliTest {
 protected:
  HardFootageFile() : CliTest("flexid_hard_footage") {}
};

/// The hard conditions: read noise 3 % of full scale (7.6 grey levels), a blur streak of 3 px at the
/// fastest, 5 % flicker, a dark blob (r 5 px) 16 px below the path's lowest point (2 px outside the
/// ring there), H.264 (OpenCV's libx264 writer, which sets crf 23: the stream's x264 options say so). The tracker's RMS error against the exposure-averaged truth, and for comparison a
/// thresholded centroid (pixels brighter than halfway between disk and background, 13 px around the truth).
TEST_F(HardFootageFile, HardConditionsH264) {
  HardScene s;
  s.path.au = 30.0;
  s.path.av = 12.0;
  s.path.period_frames = 50.0;
  s.exposure = 0.75;  // 4.1 px/frame at the fastest: a 3.0 px streak
  s.subframes = 12;
  s.distractor = true;
  s.distractor_px = {96.0 + 30.0 * std::cos(M_PI / 2 - 0.4), 48.0 + 12.0 + 16.0};  // the path's lowest point + 16 px
  s.render.read_noise = 0.03;
  s.render.flicker_amplitude = 0.05;
  const int n = test::frames(300, 60);
  const FrameRenderer r(s.render);
  std::vector<cv::Point2d> truth(static_cast<size_t>(n));
  const std::string video = p("hard.mp4");
  {
    FootageWriter w(video, s.fps, s.render.size, 8);
    std::ofstream csv(p("truth.csv"));  // for a look with FLEXID_KEEP=1
    csv << "frame,u_px,v_px\n";
    for (int k = 0; k < n; ++k) {
      w.write(test::render_hard(r, s, k, &truth[static_cast<size_t>(k)]));
      csv << k << "," << truth[static_cast<size_t>(k)].x << "," << truth[static_cast<size_t>(k)].y << "\n";
    }
    w.commit();
  }
  const std::string bytes = flexid::testing::slurp(video);
  EXPECT_NE(bytes.find("rc=crf"), std::string::npos);
  EXPECT_NE(bytes.find("crf=23.0"), std::string::npos);
  const Track t = track_footage(video, {}, {});
  ASSERT_EQ(t.rows.size(), static_cast<size_t>(n));
  double se = 0, se_thr = 0;
  int found = 0;
  auto reader = open_footage(video);
  cv::Mat f;
  for (int k = 0; k < n && reader->read(f); ++k) {
    const cv::Point2d& q = truth[static_cast<size_t>(k)];
    const TrackPoint& p = t.rows[static_cast<size_t>(k)][0];
    if (p.found) ++found, se += std::pow(cv::norm(p.uv - q), 2);
    double sx = 0, sy = 0, sn = 0;
    const double thr = 0.5 * (0.95 + 0.6) * 255.0;
    for (int y = static_cast<int>(q.y) - 13; y <= static_cast<int>(q.y) + 13; ++y)
      for (int x = static_cast<int>(q.x) - 13; x <= static_cast<int>(q.x) + 13; ++x)
        if (f.at<uint8_t>(y, x) > thr) sx += x, sy += y, sn += 1;
    se_thr += std::pow(cv::norm(cv::Point2d(sx / sn, sy / sn) - q), 2);
  }
  const double rms = std::sqrt(se / std::max(1, found)), rms_thr = std::sqrt(se_thr / n);
  std::printf("hard conditions, H.264: %d/%d found, tracker rms %.4f px, thresholded centroid rms %.4f px\n", found, n, rms,
              rms_thr);
  EXPECT_EQ(found, n);
  EXPECT_LE(rms, 0.10);
}

}  // namespace
}  // namespace flexid::tracker
