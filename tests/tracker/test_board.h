// A checkerboard (and a target in the board's plane) seen through a known camera with lens
// distortion, for the calibration tests.
#pragma once

#include <cmath>
#include <utility>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace flexid::tracker::test {

inline const cv::Matx33d kTrueK(800, 0, 322, 0, 800, 238, 0, 0, 1);
inline const std::vector<double> kTrueDist{-0.18, 0.06, 0.0005, -0.0003, 0.0};

/// Seven poses (rvec, tvec) of the board: first the plane view (facing the camera at 0.6 m, the
/// board's first corner 4 squares left of and 2.5 squares above the optical axis), then six tilted.
inline std::vector<std::pair<cv::Vec3d, cv::Vec3d>> board_poses(double square) {
  return {{{0, 0, 0}, {-4 * square, -2.5 * square, 0.6}},
          {{0.35, 0.1, 0.05}, {-0.12, -0.05, 0.55}},  {{-0.35, 0.2, -0.05}, {-0.08, -0.07, 0.6}},
          {{0.1, 0.4, 0.1}, {-0.14, -0.04, 0.58}},    {{0.15, -0.4, 0.0}, {-0.05, -0.08, 0.62}},
          {{0.3, -0.3, 0.3}, {-0.09, -0.02, 0.5}},    {{-0.25, -0.25, -0.2}, {-0.13, -0.09, 0.65}}};
}

/// Renders a 9 x 6 (inner corners) board of `square` m seen from pose (rvec, tvec) through the true
/// camera (or the camera k, dist), ss x ss supersampled: every sample's footage position is
/// undistorted (once for all views) and mapped to the board plane by the inverse homography.
class BoardRenderer {
 public:
  BoardRenderer(cv::Size size, int ss) : BoardRenderer(size, ss, kTrueK, kTrueDist) {}
  BoardRenderer(cv::Size size, int ss, const cv::Matx33d& k, const std::vector<double>& dist) : size_(size), ss_(ss) {
    std::vector<cv::Point2d> px;
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x)
        for (int sy = 0; sy < ss; ++sy)
          for (int sx = 0; sx < ss; ++sx) px.emplace_back(x - 0.5 + (sx + 0.5) / ss, y - 0.5 + (sy + 0.5) / ss);
    cv::undistortPoints(px, normalised_, k, dist, cv::noArray(), cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-12));
  }
  /// A disk-and-ring target (radii in metres) centred at board point (bx, by), in the plane of the
  /// board at pose (rvec, tvec), on a mid-grey background.
  cv::Mat render_target(cv::Vec3d rvec, cv::Vec3d tvec, cv::Point2d centre_m, double r1_m, double r2_m) const {
    const cv::Matx33d hi = homography(rvec, tvec).inv();
    cv::Mat1f img(size_);
    size_t k = 0;
    for (int y = 0; y < size_.height; ++y)
      for (int x = 0; x < size_.width; ++x) {
        double acc = 0;
        for (int s = 0; s < ss_ * ss_; ++s, ++k) {
          const cv::Vec3d b = hi * cv::Vec3d(normalised_[k].x, normalised_[k].y, 1.0);
          const double d = std::hypot(b[0] / b[2] - centre_m.x, b[1] / b[2] - centre_m.y);
          acc += d < r1_m ? 220.0 : (d < r2_m ? 40.0 : 120.0);
        }
        img(y, x) = static_cast<float>(acc / (ss_ * ss_));
      }
    cv::Mat out;
    img.convertTo(out, CV_8U);
    return out;
  }
  static cv::Matx33d homography(cv::Vec3d rvec, cv::Vec3d tvec) {
    cv::Matx33d r;
    cv::Rodrigues(rvec, r);
    return cv::Matx33d(r(0, 0), r(0, 1), tvec[0], r(1, 0), r(1, 1), tvec[1], r(2, 0), r(2, 1), tvec[2]);
  }
  cv::Mat render(cv::Vec3d rvec, cv::Vec3d tvec, double square) const {
    const cv::Matx33d hi = homography(rvec, tvec).inv();
    cv::Mat1f img(size_);
    size_t k = 0;
    for (int y = 0; y < size_.height; ++y)
      for (int x = 0; x < size_.width; ++x) {
        double acc = 0;
        for (int s = 0; s < ss_ * ss_; ++s, ++k) {
          const cv::Vec3d b = hi * cv::Vec3d(normalised_[k].x, normalised_[k].y, 1.0);
          const double bx = b[0] / b[2] / square, by = b[1] / b[2] / square;
          double v = 110;  // the wall
          if (bx >= -2 && bx < 10 && by >= -2 && by < 7) v = 230;  // white border
          if (bx >= -1 && bx < 9 && by >= -1 && by < 6)
            v = ((static_cast<int>(std::floor(bx)) + static_cast<int>(std::floor(by))) & 1) ? 230 : 25;
          acc += v;
        }
        img(y, x) = static_cast<float>(acc / (ss_ * ss_));
      }
    cv::GaussianBlur(img, img, cv::Size(), 0.8);  // the optics' blur (symmetric: corners stay put)
    cv::Mat out;
    img.convertTo(out, CV_8U);
    return out;
  }

 private:
  cv::Size size_;
  int ss_;
  std::vector<cv::Point2d> normalised_;
};

}  // namespace flexid::tracker::test
