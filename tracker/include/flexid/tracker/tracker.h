// Frame-to-frame tracking: a circular target (TargetTracker) or any textured patch (PatchTracker),
// with a motion prediction, a search window, loss detection and re-acquisition.
#pragma once

#include <opencv2/core.hpp>

#include "flexid/tracker/target.h"

namespace flexid::tracker {

struct TrackPoint {
  bool found = false;
  cv::Point2d uv;        ///< pixel centre (meaningful only when found)
  double quality = 0.0;  ///< [0, 1]; 0 when not found
};

struct TrackerOptions {
  double min_quality = 0.7;   ///< below this the frame is reported lost
  double max_search_px = 64;  ///< largest search radius around the prediction while tracking
  int global_search_after = 10;  ///< lost frames after which the whole frame is searched (every 5th frame)
};

/// Follows one circular target. Each frame: predict (constant velocity from the last two found
/// positions) and refine the centre from the prediction (refine_centre); that is accepted when it
/// converged within 2 px of the prediction with model_correlation >= min_quality. Otherwise the model
/// is located by normalised correlation in a search window around the prediction (radius
/// 3 + 1.5 |velocity| px, growing by 4 px per lost frame up to max_search_px), refined, and accepted
/// under the same quality test and within 2 px of the correlation peak. A target lost for
/// global_search_after frames is looked for over the whole frame every 5th frame, and taken only
/// within 10 + 1.5 max(2, fastest speed seen) x frames lost px of where it was lost (continuity: a
/// look-alike far away does not take the track).
class TargetTracker {
 public:
  TargetTracker(const Detection& first, const TrackerOptions& options = {});
  TrackPoint track(const cv::Mat& frame);
  const TargetModel& model() const { return model_; }

 private:
  TrackPoint locate(const cv::Mat& frame, cv::Point2d predicted, double search_px);
  TargetModel model_;
  TrackerOptions opt_;
  cv::Point2d last_, velocity_{0, 0};
  double max_speed_ = 0.0;
  bool have_velocity_ = false, last_found_ = true;
  int lost_ = 0;
  cv::Mat1f roi_f_, response_;
};

/// Follows an arbitrary textured patch (footage without a glued target): the P x P patch around the
/// seed in the first frame is the template; each frame it is located by normalised correlation in a
/// search window, then refined by Lucas-Kanade (translation, inverse compositional, gain and offset
/// normalised) against the first frame's patch. quality = the final normalised correlation.
class PatchTracker {
 public:
  PatchTracker(const cv::Mat& first_frame, cv::Point2d seed, int patch_px = 21, const TrackerOptions& options = {});
  TrackPoint track(const cv::Mat& frame);

 private:
  TrackerOptions opt_;
  int patch_;
  cv::Mat1f tmpl_, tmpl_int_, gx_, gy_;
  cv::Matx22d hessian_inv_;
  cv::Point2d last_, velocity_{0, 0};
  bool have_velocity_ = false, last_found_ = true;
  int lost_ = 0;
};

}  // namespace flexid::tracker
