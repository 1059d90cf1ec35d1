// Frames that repeat the previous one: a camera or an encoder that duplicated a frame (often in place
// of one it dropped). Such a frame carries no new sample of the motion.
#pragma once

#include <deque>
#include <vector>

#include <opencv2/core.hpp>

namespace flexid::tracker {

/// Tells repeated frames from frames of their own, comparing every 4th row of each frame with the
/// previous frame's. A frame is **repeated** when those rows are equal byte for byte, or **nearly
/// repeated** (what a lossy codec makes of a duplicate: H.264 codes it again) when their mean
/// absolute difference D is below 15 % of the median D of the last 15 frames not flagged, while that
/// median is at least one grey level (footage whose frames normally differ by noise or motion;
/// grey levels in 8-bit units, 2^bits - 1 full scale). Footage without noise, whose frames differ
/// only where the target moves, is judged by equality alone.
class RepeatedFrames {
 public:
  /// bit_depth: the footage's significant bits (8, 12, 16).
  explicit RepeatedFrames(int bit_depth = 8);
  /// True when `frame` (any type and channels, the same for every frame) repeats the previous one.
  bool next(const cv::Mat& frame);

 private:
  double level_;                   ///< one 8-bit grey level in the footage's units
  std::vector<unsigned char> prev_, cur_;
  std::deque<double> recent_;      ///< D of the last frames not flagged
};

}  // namespace flexid::tracker
