#include "flexid/tracker/checkerboard.h"

#include <cmath>
#include <complex>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace flexid::tracker {

std::optional<std::vector<cv::Point2f>> find_checkerboard(const cv::Mat& frame, cv::Size inner) {
  cv::Mat g8, grey = frame;
  if (frame.channels() != 1) cv::cvtColor(frame, grey, frame.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  if (grey.depth() == CV_16U) {
    double mn = 0, mx = 0;
    cv::minMaxLoc(grey, &mn, &mx);
    grey.convertTo(g8, CV_8U, mx > mn ? 255.0 / (mx - mn) : 1.0, mx > mn ? -mn * 255.0 / (mx - mn) : 0.0);
  } else {
    g8 = grey;
  }
  std::vector<cv::Point2f> corners;
  if (!cv::findChessboardCorners(g8, inner, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
    return std::nullopt;
  cv::cornerSubPix(g8, corners, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-4));
  return corners;
}

CheckerboardResult calibrate_checkerboard(const std::vector<std::vector<cv::Point2f>>& views, cv::Size image_size,
                                          const CheckerboardOptions& o) {
  if (!(o.square_m > 0.0 && std::isfinite(o.square_m))) throw std::invalid_argument("the square size must be a positive number of metres");
  if (views.size() < 3) throw std::invalid_argument("the board was found in " + std::to_string(views.size()) + " views; at least 3 are needed");
  if (o.plane_view >= views.size()) throw std::invalid_argument("the plane view index is beyond the views where the board was found");
  const size_t n = static_cast<size_t>(o.inner.area());
  std::vector<cv::Point3f> board;
  for (int j = 0; j < o.inner.height; ++j)
    for (int i = 0; i < o.inner.width; ++i)
      board.emplace_back(static_cast<float>(i * o.square_m), static_cast<float>(j * o.square_m), 0.0f);
  std::vector<std::vector<cv::Point3f>> objects;
  for (const auto& v : views) {
    if (v.size() != n) throw std::invalid_argument("a view has the wrong number of corners");
    objects.push_back(board);
  }
  cv::Mat k, d;
  std::vector<cv::Mat> rv, tv;
  const int flags = o.fix_k3 ? cv::CALIB_FIX_K3 : 0;
  CheckerboardResult r;
  r.reprojection_rms_px = cv::calibrateCamera(objects, views, image_size, k, d, rv, tv, flags);
  LensModel lens;
  k.convertTo(k, CV_64F);
  lens.camera_matrix = cv::Matx33d(k);
  d.convertTo(d, CV_64F);
  lens.dist_coeffs.assign(d.begin<double>(), d.end<double>());
  // The planar similarity on the plane view, in ideal pixels: u - i v = z0 + c (x + i y).
  std::vector<cv::Point2d> in(views[o.plane_view].begin(), views[o.plane_view].end()), ideal;
  cv::undistortPoints(in, ideal, lens.camera_matrix, lens.dist_coeffs, cv::noArray(), lens.camera_matrix,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
  using C = std::complex<double>;
  std::vector<C> z, w;
  C zm = 0, wm = 0;
  for (size_t m = 0; m < n; ++m) {
    const int i = static_cast<int>(m) % o.inner.width, j = static_cast<int>(m) / o.inner.width;
    z.emplace_back(ideal[m].x, -ideal[m].y);
    w.emplace_back(i * o.square_m, -j * o.square_m);
    zm += z.back(), wm += w.back();
  }
  zm /= static_cast<double>(n), wm /= static_cast<double>(n);
  C num = 0;
  double den = 0;
  for (size_t m = 0; m < n; ++m) num += (z[m] - zm) * std::conj(w[m] - wm), den += std::norm(w[m] - wm);
  const C c = num / den, z0 = zm - c * wm;
  double se = 0;
  for (size_t m = 0; m < n; ++m) se += std::norm(z[m] - (z0 + c * w[m]));
  r.plane_fit_rms_px = std::sqrt(se / static_cast<double>(n));
  PlanarCalibration p;
  p.metres_per_px = 1.0 / std::abs(c);
  p.x_axis_deg = std::arg(c) * 180.0 / M_PI;
  p.origin_px = {z0.real(), -z0.imag()};
  if (o.origin_px) p.origin_px = lens.undistort(*o.origin_px);
  r.calibration.planar = p;
  r.calibration.lens = lens;
  return r;
}

}  // namespace flexid::tracker
