#include "flexid/tracker/stereo_calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include <opencv2/calib3d.hpp>

namespace flexid::tracker {

namespace {

long frame_of(const std::vector<StereoViewPair>& views, size_t k) { return views[k].frame >= 0 ? views[k].frame : static_cast<long>(k); }

// "frames 3, 7, 9" (at most the first 10, then "...").
std::string frame_list(const std::vector<StereoViewPair>& views, const std::vector<size_t>& v) {
  std::string s = v.size() == 1 ? "frame " : "frames ";
  for (size_t i = 0; i < v.size() && i < 10; ++i) s += (i ? ", " : "") + std::to_string(frame_of(views, v[i]));
  return v.size() > 10 ? s + ", ... (" + std::to_string(v.size()) + ")" : s;
}

std::string fmt(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}

// The board's corners in the world frame: (i s, -j s, 0), row by row as findChessboardCorners lists them.
std::vector<cv::Point3f> board_points(cv::Size inner, double square_m) {
  std::vector<cv::Point3f> board;
  for (int j = 0; j < inner.height; ++j)
    for (int i = 0; i < inner.width; ++i)
      board.emplace_back(static_cast<float>(i * square_m), static_cast<float>(-j * square_m), 0.0f);
  return board;
}

void sort_pairs(const std::vector<StereoViewPair>& views, size_t corners, StereoCalibrationResult* r) {
  for (size_t k = 0; k < views.size(); ++k) {
    const auto& a = views[k].corners1;
    const auto& b = views[k].corners2;
    if ((a && a->size() != corners) || (b && b->size() != corners))
      throw std::invalid_argument("view pair " + std::to_string(k) + " has the wrong number of corners");
    if (!a) r->missed1.push_back(k);
    if (!b) r->missed2.push_back(k);
    if (a && b) r->used.push_back(k);
  }
}

void check_usable(const std::vector<StereoViewPair>& views, const StereoCalibrationOptions& o, const StereoCalibrationResult& r) {
  const size_t need = std::max<size_t>(o.min_pairs, 3), pairs = views.size();
  std::string why;
  if (!r.missed1.empty()) why += "; camera 1 misses the board in " + frame_list(views, r.missed1);
  if (!r.missed2.empty()) why += "; camera 2 misses the board in " + frame_list(views, r.missed2);
  if (r.used.size() < need)
    throw StereoCalibrationError("the board is seen by both cameras in " + std::to_string(r.used.size()) + " of " +
                                 std::to_string(pairs) + " view pairs; at least " + std::to_string(need) + " are needed" + why);
  if (std::find(r.used.begin(), r.used.end(), o.world_view) == r.used.end())
    throw StereoCalibrationError("the world view, pair " + std::to_string(o.world_view) +
                                 (o.world_view < pairs ? " (frame " + std::to_string(frame_of(views, o.world_view)) + ")" : "") +
                                 (o.world_view >= pairs ? ", is beyond the " + std::to_string(pairs) + " view pairs"
                                                        : ", does not show the board in both cameras" + why));
}

PerspectiveCamera camera_from(const cv::Mat& k, const cv::Mat& d, cv::Size size) {
  PerspectiveCamera c;
  c.image_size = size;
  cv::Mat k64, d64;
  k.convertTo(k64, CV_64F);
  d.convertTo(d64, CV_64F);
  c.camera_matrix = cv::Matx33d(k64);
  c.camera_matrix(0, 1) = 0.0;  // calibrateCamera never estimates skew
  c.dist_coeffs.assign(d64.begin<double>(), d64.end<double>());
  return c;
}

// The pairs whose RMS in either camera is largest, worst first: "pair 3 (camera 1 2.1 px, camera 2 0.4 px)".
std::string worst_pairs(const std::vector<StereoViewPair>& views, const StereoCalibrationResult& r) {
  std::vector<size_t> order(r.used.size());
  std::iota(order.begin(), order.end(), size_t{0});
  const auto worst = [&](size_t i) { return std::max(r.pair_rms_px[i][0], r.pair_rms_px[i][1]); };
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return worst(a) > worst(b); });
  std::string s;
  for (size_t n = 0; n < order.size() && n < 3; ++n) {
    const size_t i = order[n];
    s += (n ? ", " : "") + std::string("frame ") + std::to_string(frame_of(views, r.used[i])) + " (camera 1 " + fmt(r.pair_rms_px[i][0]) +
         " px, camera 2 " + fmt(r.pair_rms_px[i][1]) + " px)";
  }
  return s;
}

// Camera 1's pose in the world view (solvePnP on its refined intrinsics); camera 2's through R, T.
void place_in_world(const std::vector<cv::Point3f>& board, const std::vector<cv::Point2f>& corners1, const cv::Matx33d& r,
                    const cv::Vec3d& t, StereoCalibrationResult* out) {
  cv::Mat rvec, tvec;
  cv::solvePnP(board, corners1, out->camera1.camera_matrix, out->camera1.dist_coeffs, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE);
  cv::Mat r1;
  cv::Rodrigues(rvec, r1);
  out->camera1.rotation = cv::Matx33d(r1);
  out->camera1.translation_m = cv::Vec3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  out->camera2.rotation = r * out->camera1.rotation;
  out->camera2.translation_m = r * out->camera1.translation_m + t;
}

}  // namespace

StereoCalibrationResult calibrate_stereo(const std::vector<StereoViewPair>& views, cv::Size size1, cv::Size size2,
                                         const StereoCalibrationOptions& o) {
  if (!(o.square_m > 0.0 && std::isfinite(o.square_m))) throw std::invalid_argument("the square size must be a positive number of metres");
  if (o.inner.width < 3 || o.inner.height < 3) throw std::invalid_argument("the board needs at least 3 x 3 inner corners");
  StereoCalibrationResult r;
  sort_pairs(views, static_cast<size_t>(o.inner.area()), &r);
  check_usable(views, o, r);
  const std::vector<cv::Point3f> board = board_points(o.inner, o.square_m);
  std::vector<std::vector<cv::Point3f>> objects(r.used.size(), board);
  std::vector<std::vector<cv::Point2f>> p1, p2;
  for (size_t k : r.used) p1.push_back(*views[k].corners1), p2.push_back(*views[k].corners2);
  const int flags = o.fix_k3 ? cv::CALIB_FIX_K3 : 0;
  cv::Mat k1, d1, k2, d2, rm, tm, e, f, per_view;
  std::vector<cv::Mat> rv, tv;
  cv::calibrateCamera(objects, p1, size1, k1, d1, rv, tv, flags);
  cv::calibrateCamera(objects, p2, size2, k2, d2, rv, tv, flags);
  // image_size only initialises intrinsics, which are given: each camera keeps its own.
  r.reprojection_rms_px = cv::stereoCalibrate(objects, p1, p2, k1, d1, k2, d2, size1, rm, tm, e, f, per_view,
                                              flags | cv::CALIB_USE_INTRINSIC_GUESS,
                                              cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-10));
  for (int i = 0; i < per_view.rows; ++i) r.pair_rms_px.emplace_back(per_view.at<double>(i, 0), per_view.at<double>(i, 1));
  if (!(r.reprojection_rms_px <= o.max_rms_px))
    throw StereoCalibrationError("the reprojection RMS is " + fmt(r.reprojection_rms_px) + " px, above the limit of " + fmt(o.max_rms_px) +
                                 " px; the worst view pairs: " + worst_pairs(views, r) + " (a board that moved between the two exposures, "
                                 "unsynchronised views, or a wrong --board)");
  r.camera1 = camera_from(k1, d1, size1);
  r.camera2 = camera_from(k2, d2, size2);
  const size_t wv = static_cast<size_t>(std::find(r.used.begin(), r.used.end(), o.world_view) - r.used.begin());
  place_in_world(board, p1[wv], cv::Matx33d(rm), cv::Vec3d(tm.at<double>(0), tm.at<double>(1), tm.at<double>(2)), &r);
  r.camera1.validate();
  r.camera2.validate();
  return r;
}

}  // namespace flexid::tracker
