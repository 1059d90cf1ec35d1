// A stereo pair from synchronous checkerboard views: each camera's intrinsics (calibrateCamera),
// the pair's relative pose refined jointly (stereoCalibrate), and the world frame from one view pair.
#pragma once

#include <optional>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>

#include "flexid/tracker/perspective_camera.h"

namespace flexid::tracker {

/// One synchronous pair of views: the board's inner corners in camera 1 and in camera 2
/// (find_checkerboard's), nullopt where that camera did not find the board.
struct StereoViewPair {
  std::optional<std::vector<cv::Point2f>> corners1, corners2;
  long frame = -1;  ///< the pair's frame in the footage, for messages (-1: its index in the views)
};

struct StereoCalibrationOptions {
  cv::Size inner{9, 6};        ///< inner corners: columns x rows
  double square_m = 0.0;       ///< side of one square [m]
  size_t world_view = 0;       ///< the pair (index into the views) whose board pose is the world frame
  size_t min_pairs = 4;        ///< usable pairs needed (both views show the board)
  double max_rms_px = 1.0;     ///< stereoCalibrate's RMS above this is an error
  bool fix_k3 = true;          ///< k1 k2 p1 p2 only (k3 over-fits with few views)
};

struct StereoCalibrationResult {
  PerspectiveCamera camera1, camera2;  ///< world -> camera, image_size set, names empty
  double reprojection_rms_px = 0.0;    ///< stereoCalibrate's RMS over both cameras and every usable pair
  std::vector<size_t> used;            ///< the usable pairs (indices into the views)
  std::vector<size_t> missed1, missed2;  ///< pairs dropped because camera 1 / camera 2 missed the board
  /// Per usable pair (in `used`'s order): the RMS reprojection error in camera 1 and camera 2 [px].
  std::vector<cv::Vec2d> pair_rms_px;
  double baseline_m() const { return cv::norm(camera1.centre_m() - camera2.centre_m()); }
};

/// Why a stereo calibration was refused; the message names the pairs concerned (by their frame) and why.
class StereoCalibrationError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Calibrates the pair. The board's corner (i, j) (column i along its first row, row j) is at
/// world (i * square_m, -j * square_m, 0) in the world view: world x along the board's first row,
/// y against the row index (up for a board whose rows run down the image), z = x cross y (towards
/// the cameras), the origin at the first inner corner. Both cameras: X_c = R X_w + t. Pairs where a
/// camera missed the board are dropped (counted in missed1/missed2). Each camera is calibrated alone
/// (calibrateCamera, k3 fixed unless !fix_k3), then stereoCalibrate refines both cameras and R, T
/// together (CALIB_USE_INTRINSIC_GUESS); camera 1's pose in the world view is solvePnP's on its
/// refined intrinsics, camera 2's follows through R, T. Throws StereoCalibrationError: fewer than
/// min_pairs usable pairs (or 3), the world view not usable, an RMS above max_rms_px (naming the
/// worst pairs); std::invalid_argument for bad options or corner counts.
StereoCalibrationResult calibrate_stereo(const std::vector<StereoViewPair>& views, cv::Size image_size1, cv::Size image_size2,
                                         const StereoCalibrationOptions& options);

}  // namespace flexid::tracker
