// flexid calibrate IMAGES_OR_VIDEO --square-m S [--board COLSxROWS] -o calibration.yaml: camera
// matrix and lens distortion from checkerboard views, the planar map from the view in the beam's plane.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "atomic_file.h"
#include "calibration_yaml.h"
#include "flexid/tracker/checkerboard.h"
#include "flexid/tracker/footage.h"
#include "input_error.h"
#include "option_checks.h"
#include "verbs.h"

namespace flexid::app {

namespace {

struct CalibrateArgs {
  std::string input;
  double square_m = 0.0;
  std::string board = "9x6";
  long plane_view = -1;
  std::string origin_px;
  int max_views = 60;
  std::string output;
};

void run_calibrate(const CalibrateArgs& a) {
  using namespace tracker;
  int cols = 0, rows = 0;
  char tail = 0;
  if (std::sscanf(a.board.c_str(), "%dx%d%c", &cols, &rows, &tail) != 2 || cols < 3 || rows < 3)
    throw InputError("--board", "'" + a.board + "' must be COLSxROWS of inner corners, each at least 3 (e.g. 9x6)");
  if (!(a.square_m > 0 && std::isfinite(a.square_m))) throw InputError("--square-m", "must be the side of one square in metres (> 0)");
  CheckerboardOptions o;
  o.inner = {cols, rows};
  o.square_m = a.square_m;
  if (!a.origin_px.empty()) {
    double u = 0, v = 0;
    if (std::sscanf(a.origin_px.c_str(), "%lf,%lf%c", &u, &v, &tail) != 2 || !std::isfinite(u) || !std::isfinite(v))
      throw InputError("--origin-px", "'" + a.origin_px + "' must be U,V (footage pixels)");
    o.origin_px = cv::Point2d(u, v);
  }
  std::unique_ptr<FootageReader> reader;
  try {
    reader = open_footage(a.input, {1.0});  // the frame rate does not matter here
  } catch (const std::exception& e) {
    throw InputError(a.input, e.what());
  }
  const FootageInfo info = reader->info();
  const long step = info.frame_count > a.max_views ? (info.frame_count + a.max_views - 1) / a.max_views : 1;
  std::vector<std::vector<cv::Point2f>> views;
  std::vector<long> frames;
  cv::Mat f;
  long i = 0;
  try {
    for (; reader->read(f); ++i) {
      if (f.empty() || (i % step != 0 && i != a.plane_view)) continue;  // empty: a frame that cannot be read
      auto c = find_checkerboard(f, o.inner);
      if (!c) continue;
      views.push_back(*c);
      frames.push_back(i);
    }
  } catch (const FootageError& e) {
    throw InputError(a.input, e.what());
  }
  const long plane_frame = a.plane_view >= 0 ? a.plane_view : (frames.empty() ? 0 : frames.front());
  size_t pv = frames.size();
  for (size_t k = 0; k < frames.size(); ++k)
    if (frames[k] == plane_frame) pv = k;
  if (views.size() >= 3 && pv == frames.size())
    throw InputError(a.input, "the board (" + a.board + " inner corners) was not found in the plane view, frame " + std::to_string(plane_frame));
  o.plane_view = pv;
  CheckerboardResult r;
  try {
    r = calibrate_checkerboard(views, {info.width, info.height}, o);
  } catch (const std::invalid_argument& e) {
    throw InputError(a.input, std::string(e.what()) + " (board " + a.board + " inner corners; check --board)");
  }
  std::ostringstream extra, comment;
  char b[200];
  std::snprintf(b, sizeof b, "image_size_px: [%d, %d]\nreprojection_rms_px: %.5f\nsquare_m: %.9g\n", info.width, info.height,
                r.reprojection_rms_px, a.square_m);
  extra << b;
  comment << "flexid calibrate " << a.input << ": board " << a.board << " inner corners, " << views.size()
          << " views, plane view = frame " << plane_frame << " (planar fit RMS " << r.plane_fit_rms_px << " px)";
  write_file_atomically(a.output, calibration_yaml(r.calibration, comment.str(), extra.str()));
  std::cerr << "flexid calibrate: board found in " << views.size() << " of " << i << " frames; reprojection RMS "
            << r.reprojection_rms_px << " px; " << r.calibration.planar.metres_per_px << " m/px from frame " << plane_frame
            << " (planar fit RMS " << r.plane_fit_rms_px << " px); wrote " << a.output << std::endl;
}

}  // namespace

Verb add_calibrate(CLI::App& app) {
  auto a = std::make_shared<CalibrateArgs>();
  CLI::App* cmd = app.add_subcommand("calibrate", "Camera matrix, lens distortion and the planar scale from checkerboard views");
  cmd->add_option("input", a->input, "a folder of numbered images or a video of the checkerboard in several poses")->required();
  cmd->add_option("--square-m", a->square_m, "side of one checkerboard square [m]")
      ->required()
      ->check(check::positive());
  cmd->add_option("--board", a->board, "inner corners COLSxROWS (default 9x6)");
  cmd->add_option("--plane-view", a->plane_view,
                  "frame index (0-based) of the view with the board in the beam's plane (default: the first frame where the board is found)")
      ->check(check::whole_at_least(0));
  cmd->add_option("--origin-px", a->origin_px, "U,V: footage pixel of the world origin (the clamp); default: the board's first corner");
  cmd->add_option("--max-views", a->max_views, "at most about this many frames are searched for the board (default 60)")
      ->check(check::whole_at_least(1));
  cmd->add_option("-o,--output", a->output, "calibration.yaml")->required();
  return {cmd, [a] { run_calibrate(*a); }};
}

}  // namespace flexid::app
