// Frames that repeat the previous one: a camera or an encoder that duplicated a frame (often in place
// of one it dropped). Such a frame carries no new sample of the motion.
#pragma once

#include <deque>

#include <opencv2/core.hpp>

namespace flexid::tracker {

/// Tells repeated frames from frames of their own, comparing each frame with the previous one. A
/// frame is **repeated** when every 4th row is equal byte for byte, or **nearly repeated** (what a
/// lossy codec makes of a duplicate: H.264 codes it again) when the mean absolute difference D of
/// every 16th row is below 15 % of the median D of the last 15 frames not flagged, while that
/// median is at least one grey level (footage whose frames normally differ by noise or motion;
/// grey levels in 8-bit units, 2^bits - 1 full scale). Footage without noise, whose frames differ
/// only where the target moves, is judged by equality alone.
class RepeatedFrames {
 public:
  /// bit_depth: the footage's significant bits (8, 12, 16).
  explicit RepeatedFrames(int bit_depth = 8);
  /// True when `frame` (8 or 16 bit, any channels) repeats the previous one. The previous frame is
  /// kept by reference: give every frame in a buffer of its own (or a copy).
  bool next(const cv::Mat& frame);

 private:
  double level_;                   ///< one 8-bit grey level in the footage's units
  cv::Mat prev_;
  std::deque<double> recent_;      ///< D of the last frames not flagged
};

}  // namespace flexid::tracker
