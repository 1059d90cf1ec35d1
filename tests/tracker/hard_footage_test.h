// Footage as it comes, rendered by the production renderer (tracker/render.h) with analytic truth: a
// ringed target on a swinging path, motion-blurred over the exposure (the streak is what the exposure
// sees), sensor noise, flicker, a dark blob beside the path. The truth is the exposure-averaged
// centre, computed from the path, never from the tracker.
#pragma once

#include <cmath>
#include <vector>

#include <opencv2/core.hpp>

#include "flexid/tracker/render.h"

namespace flexid::tracker::test {

/// u = cu + au e^(-t/decay) cos(w t + phase), v = cv + av e^(-t/decay) sin(w t + phase + 0.4),
/// w = 2 pi / period, t in frames. The default phase starts the footage at full speed.
struct Swing {
  cv::Point2d centre{96.0, 48.0};
  double au = 60.0, av = 8.0, period_frames = 16.0, decay_frames = 1e9, phase = -M_PI / 2;
  cv::Point2d at(double t) const {
    const double e = std::exp(-t / decay_frames), w = 2.0 * M_PI / period_frames;
    return {centre.x + au * e * std::cos(w * t + phase), centre.y + av * e * std::sin(w * t + phase + 0.4)};
  }
  /// The fastest motion [px/frame]: |d/dt| at most sqrt(au^2 + av^2) w.
  double peak_speed() const { return std::hypot(au, av) * 2.0 * M_PI / period_frames; }
};

struct HardScene {
  Swing path;
  double exposure = 0.25;   ///< fraction of the frame interval the shutter is open
  int subframes = 12;       ///< instants averaged over the exposure
  double fps = 500.0;       ///< for the flicker's time
  bool distractor = false;  ///< a dark blob (r 5 px) at distractor_px
  cv::Point2d distractor_px{0, 0};
  RenderOptions render;
  HardScene() {
    render.size = {192, 96};
    render.supersample = 3;
    render.read_noise = 0.005;
    render.vignette = 0.1;
  }
};

/// Frame k and its truth (the mean of the target's centres over the exposure).
inline cv::Mat render_hard(const FrameRenderer& r, const HardScene& s, long k, cv::Point2d* truth) {
  std::vector<RenderScene> exposure;
  cv::Point2d sum(0, 0);
  for (int m = 0; m < s.subframes; ++m) {
    const double t = static_cast<double>(k) + s.exposure * ((m + 0.5) / s.subframes - 0.5);
    RenderScene sc;
    if (s.distractor) {
      RenderTarget blob;
      blob.centre_px = s.distractor_px;
      blob.inner_radius_px = blob.outer_radius_px = 5.0;
      blob.disk_intensity = 0.08;
      sc.targets.push_back(blob);
    }
    RenderTarget t0;
    t0.centre_px = s.path.at(t);
    t0.inner_radius_px = 6.0;
    t0.outer_radius_px = 9.0;
    sc.targets.push_back(t0);
    sum += t0.centre_px;
    exposure.push_back(sc);
  }
  *truth = sum * (1.0 / s.subframes);
  return r.render(exposure, k, static_cast<double>(k) / s.fps);
}

}  // namespace flexid::tracker::test
