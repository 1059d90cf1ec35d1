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
  /// Search radius while no motion is known (the first frame, the frame after a re-acquisition): the
  /// target may already move this fast [px/frame].
  double unknown_motion_px = 32;
  int global_search_after = 10;  ///< lost frames after which the whole frame is searched (every 5th frame)
};

/// Where the target should be in the next frame, from its last found positions: constant
/// acceleration from three consecutive ones (p + v + a), constant velocity from two, else the last
/// position. The search radius covers what that prediction can miss: 3 + 1.5 (|v| + |a|) px with a
/// known motion, TrackerOptions::unknown_motion_px without; 4 px more per lost frame; at most
/// max_search_px. A repeated frame (skip()) is no observation: the motion is carried over it (the
/// next prediction is g = 2 frames ahead: p + g v + a g (g + 1) / 2, the radius scaled alike).
class MotionPredictor {
 public:
  explicit MotionPredictor(cv::Point2d start) : p_{start, start, start} {}
  cv::Point2d predict() const;
  double search_px(const TrackerOptions& o) const;
  void found(cv::Point2d p);
  void lost() { run_ = 0, ++lost_, gap_ = 1; }
  /// A frame that repeats the previous image: the next find is one frame further away.
  void skip() { gap_ += lost_ == 0 ? 1 : 0; }
  cv::Point2d last() const { return p_[0]; }
  bool last_found() const { return lost_ == 0; }
  int lost_frames() const { return lost_; }
  double max_speed() const { return max_speed_; }  ///< the fastest frame-to-frame motion seen [px]

 private:
  cv::Point2d p_[3];  ///< the last found positions, newest first
  int run_ = 0;       ///< consecutive found frames ending with p_[0] (0: p_[0] is the start, not a find)
  int lost_ = 0;
  int gap_ = 1;               ///< frames from p_[0] to the frame being predicted
  double dt_[2] = {1, 1};     ///< frames between p_[1] and p_[0], p_[2] and p_[1]
  double max_speed_ = 0.0;
};

/// Follows one circular target. Each frame: predict (MotionPredictor) and refine the centre from the
/// prediction (refine_centre); that is accepted when it converged within 2 px of the prediction with
/// model_correlation >= min_quality. Otherwise the model is located by normalised correlation in a
/// search window around the prediction (MotionPredictor::search_px), refined, and accepted
/// under the same quality test and within 2 px of the correlation peak. A target lost for
/// global_search_after frames is looked for over the whole frame every 5th frame, and taken only
/// within 10 + 1.5 max(2, fastest speed seen) x frames lost px of where it was lost (continuity: a
/// look-alike far away does not take the track). The quality of a moving target (below 0.9 sharp, at
/// least 2 px from the last find) is the best of the sharp model and the model blurred along its
/// travel d since the last frame by a streak of d/4, d/2 or d (the exposure's part of the interval).
class TargetTracker {
 public:
  TargetTracker(const Detection& first, const TrackerOptions& options = {});
  /// `repeated`: the frame repeats the previous image (RepeatedFrames): the centre is refined where
  /// it was found last and the motion is carried over the frame, not learnt from it. An empty frame
  /// (one that cannot be read) is lost.
  TrackPoint track(const cv::Mat& frame, bool repeated = false);
  const TargetModel& model() const { return model_; }

 private:
  TrackPoint locate(const cv::Mat& frame, cv::Point2d predicted, double search_px);
  double quality(const cv::Mat& frame, cv::Point2d centre) const;
  TargetModel model_;
  TrackerOptions opt_;
  MotionPredictor motion_;
  cv::Mat1f roi_f_, response_;
};

/// Follows an arbitrary textured patch (footage without a glued target): the P x P patch around the
/// seed in the first frame is the template; each frame it is located by normalised correlation in a
/// search window around the prediction (MotionPredictor), then refined by Lucas-Kanade (translation, inverse compositional, gain and offset
/// normalised) against the first frame's patch. quality = the final normalised correlation.
class PatchTracker {
 public:
  PatchTracker(const cv::Mat& first_frame, cv::Point2d seed, int patch_px = 21, const TrackerOptions& options = {});
  /// `repeated`: as TargetTracker::track.
  TrackPoint track(const cv::Mat& frame, bool repeated = false);

 private:
  TrackPoint measure(const cv::Mat& frame, cv::Point2d predicted, double search_px) const;
  TrackerOptions opt_;
  int patch_;
  cv::Mat1f tmpl_, tmpl_int_, gx_, gy_;
  cv::Matx22d hessian_inv_;
  MotionPredictor motion_;
};

}  // namespace flexid::tracker
