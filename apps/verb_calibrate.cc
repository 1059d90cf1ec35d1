// flexid calibrate IMAGES_OR_VIDEO --square-m S [--board COLSxROWS] -o calibration.yaml: camera
// matrix and lens distortion from checkerboard views, the planar map from the view in the beam's plane.
// flexid calibrate --points U1,V1 U2,V2 --distance-m D -o calibration.yaml: the planar map from two
// points a known distance apart, with the scale's standard uncertainty.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "atomic_file.h"
#include "calibrate_stereo.h"
#include "calibration_yaml.h"
#include "flexid/tracker/checkerboard.h"
#include "flexid/tracker/footage.h"
#include "input_error.h"
#include "option_checks.h"
#include "ruler_calibration.h"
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
  std::vector<std::string> points;
  double distance_m = 0.0, point_std_px = 0.5, distance_std_m = 0.0, x_axis_deg = 0.0;
  std::vector<std::string> stereo;  ///< LEFT RIGHT
  long world_view = -1;
};

// The shortest text that reads back as the same double.
std::string num(double x) {
  char b[40];
  const auto r = std::to_chars(b, b + sizeof b, x);
  return std::string(b, r.ptr);
}

cv::Point2d pixel_pair(const std::string& text, const std::string& option) {
  const auto p = parse_pixel_pair(text);
  if (!p) throw InputError(option, "'" + text + "' must be U,V (two numbers of footage pixels separated by a comma, e.g. 412,96.5)");
  return *p;
}

// --points mode: nothing but the two points, the distance and the optional origin and angle.
void run_points(const CalibrateArgs& a, const CLI::App& cmd) {
  if (!a.input.empty()) throw InputError(a.input, "--points needs no footage: give either --points or IMAGES_OR_VIDEO, not both");
  for (const char* o : {"--square-m", "--board", "--plane-view", "--max-views"})
    if (cmd.count(o)) throw InputError(o, "belongs to the checkerboard calibration; --points takes --distance-m, --origin, --x-axis-deg");
  if (a.points.size() != 2) throw InputError("--points", "needs two points U1,V1 U2,V2");
  if (!cmd.count("--distance-m")) throw CLI::RequiredError("--distance-m");
  RulerInput in;
  in.p1_px = pixel_pair(a.points[0], "--points");
  in.p2_px = pixel_pair(a.points[1], "--points");
  if (!a.origin_px.empty()) in.origin_px = pixel_pair(a.origin_px, "--origin");
  in.distance_m = a.distance_m;
  in.point_std_px = a.point_std_px;
  in.distance_std_m = a.distance_std_m;
  if (cmd.count("--x-axis-deg")) in.x_axis_deg = a.x_axis_deg;
  RulerCalibration r;
  try {
    r = calibration_from_points(in);
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    const size_t colon = what.find(": ");
    throw InputError(what.substr(0, colon), what.substr(colon + 2));
  }
  tracker::CameraCalibration c;
  c.planar = r.planar;
  const std::string extra = "scale_std_m_per_px: " + num(r.scale_std_m_per_px) + "\npoint_std_px: " + num(a.point_std_px) +
                            "\ndistance_m: " + num(a.distance_m) + "\ndistance_std_m: " + num(a.distance_std_m) +
                            "\npoints_px: [[" + num(in.p1_px.x) + ", " + num(in.p1_px.y) + "], [" + num(in.p2_px.x) + ", " +
                            num(in.p2_px.y) + "]]\n";
  write_file_atomically(a.output, calibration_yaml(c, "flexid calibrate --points: two points " + num(r.length_px) + " px apart, " +
                                                          num(a.distance_m) + " m", extra));
  std::cerr << "flexid calibrate: " << r.length_px << " px for " << a.distance_m << " m: " << r.planar.metres_per_px << " +- "
            << r.scale_std_m_per_px << " m/px (" << 100.0 * r.scale_std_m_per_px / r.planar.metres_per_px << " %); wrote " << a.output
            << std::endl;
}

// --stereo LEFT RIGHT: the checkerboard options that apply to a pair, and --world-view.
void run_stereo(const CalibrateArgs& a, const CLI::App& cmd) {
  if (!a.input.empty()) throw InputError(a.input, "--stereo takes the two footages itself (--stereo LEFT RIGHT): give no other footage");
  for (const char* o : {"--points", "--distance-m", "--point-std-px", "--distance-std-m", "--x-axis-deg", "--plane-view", "--origin-px"})
    if (cmd.count(o)) throw InputError(o, "does not apply to --stereo (its world frame is the board in --world-view)");
  if (!cmd.count("--square-m")) throw CLI::RequiredError("--square-m");
  StereoCalibrateArgs s;
  s.left = a.stereo.at(0);
  s.right = a.stereo.at(1);
  s.square_m = a.square_m;
  s.board = a.board;
  s.world_view = a.world_view;
  s.max_views = a.max_views;
  s.output = a.output;
  run_calibrate_stereo(s);
}

void run_calibrate(const CalibrateArgs& a, const CLI::App& cmd) {
  using namespace tracker;
  if (cmd.count("--stereo")) return run_stereo(a, cmd);
  if (cmd.count("--world-view")) throw InputError("--world-view", "belongs to --stereo LEFT RIGHT (one camera: --plane-view)");
  if (cmd.count("--points")) return run_points(a, cmd);
  for (const char* o : {"--distance-m", "--point-std-px", "--distance-std-m", "--x-axis-deg"})
    if (cmd.count(o)) throw InputError(o, "belongs to the calibration from two points (--points)");
  if (a.input.empty()) throw CLI::RequiredError("input");
  if (!cmd.count("--square-m")) throw CLI::RequiredError("--square-m");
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
  cmd->add_option("input", a->input, "a folder of numbered images or a video of the checkerboard in several poses");
  cmd->add_option("--square-m", a->square_m, "side of one checkerboard square [m] (required with IMAGES_OR_VIDEO)")
      ->check(check::positive());
  cmd->add_option("--board", a->board, "inner corners COLSxROWS (default 9x6)");
  cmd->add_option("--plane-view", a->plane_view,
                  "frame index (0-based) of the view with the board in the beam's plane (default: the first frame where the board is found)")
      ->check(check::whole_at_least(0));
  cmd->add_option("--origin-px,--origin", a->origin_px,
                  "U,V: footage pixel of the world origin (the clamp); default: the board's first corner, or the first of --points");
  cmd->add_option("--max-views", a->max_views, "at most about this many frames are searched for the board (default 60)")
      ->check(check::whole_at_least(1));
  cmd->add_option("--points", a->points, "U1,V1 U2,V2: two footage pixels a known distance apart (instead of a checkerboard)")
      ->expected(2);
  cmd->add_option("--distance-m", a->distance_m, "with --points: the two points' distance in the beam's plane [m]")->check(check::positive());
  cmd->add_option("--point-std-px", a->point_std_px, "with --points: standard uncertainty of each coordinate of each point [px] (default 0.5)")
      ->check(check::non_negative());
  cmd->add_option("--distance-std-m", a->distance_std_m, "with --points: standard uncertainty of --distance-m [m] (default 0)")
      ->check(check::non_negative());
  cmd->add_option("--x-axis-deg", a->x_axis_deg, "with --points: world +x, counter-clockwise from image +u [deg] (default: from the first point towards the second)")
      ->check(check::finite());
  cmd->add_option("--stereo", a->stereo, "LEFT RIGHT: a stereo pair from synchronous checkerboard footage of camera 1 and camera 2 "
                  "(writes 'cameras:' with two entries)")
      ->expected(2)
      ->allow_extra_args(false);
  cmd->add_option("--world-view", a->world_view,
                  "with --stereo: frame index (0-based) whose board pose is the world frame (default: the first pair where both "
                  "cameras find the board)")
      ->check(check::whole_at_least(0));
  cmd->add_option("-o,--output", a->output, "calibration.yaml")->required();
  return {cmd, [a, cmd] { run_calibrate(*a, *cmd); }};
}

}  // namespace flexid::app
