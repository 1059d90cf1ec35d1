// Camera calibration from checkerboard views (OpenCV findChessboardCorners, cornerSubPix,
// calibrateCamera), and the planar scale and axes from one view of the board in the beam's plane.
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "flexid/tracker/camera_model.h"

namespace flexid::tracker {

/// The inner corners of a board with `inner` = (columns, rows) of inner corners, refined to sub-pixel
/// (cornerSubPix, 11 x 11 window); nullopt when the board is not found. `frame` CV_8U or CV_16U.
std::optional<std::vector<cv::Point2f>> find_checkerboard(const cv::Mat& frame, cv::Size inner);

struct CheckerboardOptions {
  cv::Size inner{9, 6};                  ///< inner corners: columns x rows
  double square_m = 0.0;                 ///< side of one square [m]
  size_t plane_view = 0;                 ///< which view (index into `views`) lies in the beam's plane
  std::optional<cv::Point2d> origin_px;  ///< footage pixel of the world origin; default: the board's first corner
  bool fix_k3 = true;                    ///< k1 k2 p1 p2 only (k3 over-fits with few views)
};

struct CheckerboardResult {
  CameraCalibration calibration;
  double reprojection_rms_px = 0.0;  ///< calibrateCamera's RMS over all views
  double plane_fit_rms_px = 0.0;     ///< residual of the planar similarity fit on the plane view (ideal pixels)
};

/// Calibrates from the corners of >= 3 views (at least one tilted view is needed for the focal
/// length). The planar map comes from the plane view: its corners undistorted, board corner (i, j)
/// at world (i * square_m, -j * square_m) (x along the board's first row, y up for a board whose rows
/// go down the image), fitted by a least-squares similarity. Throws std::invalid_argument.
CheckerboardResult calibrate_checkerboard(const std::vector<std::vector<cv::Point2f>>& views, cv::Size image_size,
                                          const CheckerboardOptions& options);

}  // namespace flexid::tracker
