#include "calibrate_stereo.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "atomic_file.h"
#include "calibration_yaml.h"
#include "flexid/tracker/checkerboard.h"
#include "flexid/tracker/footage.h"
#include "flexid/tracker/stereo_calibration.h"
#include "input_error.h"

namespace flexid::app {

namespace {

std::unique_ptr<tracker::FootageReader> open_or_explain(const std::string& path) {
  try {
    return tracker::open_footage(path, {1.0});  // the frame rate does not matter here
  } catch (const std::exception& e) {
    throw InputError(path, e.what());
  }
}

// One frame of one footage; false at its end. FootageError names the file.
bool read_frame(tracker::FootageReader& r, const std::string& path, cv::Mat& f) {
  try {
    return r.read(f);
  } catch (const tracker::FootageError& e) {
    throw InputError(path, e.what());
  }
}

struct Views {
  std::vector<tracker::StereoViewPair> pairs;
  long frames = 0;
};

// Both footages in step; every step-th frame (and the world view) searched for the board in each.
Views find_boards(const StereoCalibrateArgs& a, cv::Size inner, cv::Size* size1, cv::Size* size2) {
  auto r1 = open_or_explain(a.left), r2 = open_or_explain(a.right);
  *size1 = {r1->info().width, r1->info().height};
  *size2 = {r2->info().width, r2->info().height};
  const long n1 = r1->info().frame_count, n2 = r2->info().frame_count, n = std::max(n1, n2);
  if (n1 >= 0 && n2 >= 0 && n1 != n2)
    throw InputError(n1 < n2 ? a.left : a.right, "holds " + std::to_string(std::min(n1, n2)) + " frames and " + (n1 < n2 ? a.right : a.left) +
                                                     " " + std::to_string(n) + ": the two recordings must be synchronous, frame for frame");
  const long step = n > a.max_views ? (n + a.max_views - 1) / a.max_views : 1;
  Views v;
  cv::Mat f1, f2;
  for (;; ++v.frames) {
    const bool ok1 = read_frame(*r1, a.left, f1), ok2 = read_frame(*r2, a.right, f2);
    if (ok1 != ok2) {
      const std::string& shorter = ok1 ? a.right : a.left;
      throw InputError(shorter, "ends after " + std::to_string(v.frames) + " frames while " + (ok1 ? a.left : a.right) +
                                    " goes on: the two recordings must be synchronous, frame for frame");
    }
    if (!ok1) break;
    if (v.frames % step != 0 && v.frames != a.world_view) continue;
    tracker::StereoViewPair p;
    p.frame = v.frames;
    if (!f1.empty()) p.corners1 = tracker::find_checkerboard(f1, inner);  // empty: a frame that cannot be read
    if (!f2.empty()) p.corners2 = tracker::find_checkerboard(f2, inner);
    v.pairs.push_back(std::move(p));
  }
  return v;
}

std::string camera_summary(const tracker::PerspectiveCamera& c) {
  char b[160];
  std::snprintf(b, sizeof b, "fx %.1f, fy %.1f px, k1 %.4f", c.camera_matrix(0, 0), c.camera_matrix(1, 1),
                c.dist_coeffs.empty() ? 0.0 : c.dist_coeffs[0]);
  return b;
}

}  // namespace

void run_calibrate_stereo(const StereoCalibrateArgs& a) {
  int cols = 0, rows = 0;
  char tail = 0;
  if (std::sscanf(a.board.c_str(), "%dx%d%c", &cols, &rows, &tail) != 2 || cols < 3 || rows < 3)
    throw InputError("--board", "'" + a.board + "' must be COLSxROWS of inner corners, each at least 3 (e.g. 9x6)");
  if (!(a.square_m > 0 && std::isfinite(a.square_m))) throw InputError("--square-m", "must be the side of one square in metres (> 0)");
  tracker::StereoCalibrationOptions o;
  o.inner = {cols, rows};
  o.square_m = a.square_m;
  cv::Size size1, size2;
  const Views v = find_boards(a, o.inner, &size1, &size2);
  if (a.world_view >= v.frames)
    throw InputError("--world-view", std::to_string(a.world_view) + " is beyond the footage's " + std::to_string(v.frames) + " frames");
  o.world_view = v.pairs.size();
  for (size_t k = 0; k < v.pairs.size() && o.world_view == v.pairs.size(); ++k)
    if (a.world_view >= 0 ? v.pairs[k].frame == a.world_view : (v.pairs[k].corners1 && v.pairs[k].corners2)) o.world_view = k;
  if (a.world_view < 0 && o.world_view == v.pairs.size()) o.world_view = 0;  // no pair at all: the library says why
  tracker::StereoCalibrationResult r;
  try {
    r = tracker::calibrate_stereo(v.pairs, size1, size2, o);
  } catch (const std::invalid_argument& e) {
    throw InputError(a.left + " (camera 1), " + a.right + " (camera 2)", std::string(e.what()) + " (board " + a.board + " inner corners; check --board)");
  }
  tracker::CameraCalibration c;
  r.camera1.name = "left";
  r.camera2.name = "right";
  c.cameras = {r.camera1, r.camera2};
  c.reprojection_rms_px = r.reprojection_rms_px;
  const long world_frame = v.pairs[o.world_view].frame;
  std::ostringstream comment, extra;
  comment << "flexid calibrate --stereo " << a.left << " " << a.right << ": board " << a.board << " inner corners, " << r.used.size()
          << " view pairs, world = the board in frame " << world_frame << ", baseline " << r.baseline_m() << " m";
  extra << "square_m: " << a.square_m << "\n";
  write_file_atomically(a.output, calibration_yaml(c, comment.str(), extra.str()));
  std::cerr << "flexid calibrate: board in both views in " << r.used.size() << " of " << v.pairs.size() << " pairs searched ("
            << v.frames << " frames; camera 1 missed " << r.missed1.size() << ", camera 2 missed " << r.missed2.size()
            << "); reprojection RMS " << r.reprojection_rms_px << " px; baseline " << r.baseline_m() << " m; camera 1 "
            << camera_summary(r.camera1) << "; camera 2 " << camera_summary(r.camera2) << "; world = the board in frame " << world_frame
            << "; wrote " << a.output << std::endl;
}

}  // namespace flexid::app
