// flexid track: footage in, TRACK.csv out (interface.md).
#include "verb_track.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "atomic_file.h"
#include "calibration_yaml.h"
#include "flexid/tracker/footage.h"
#include "flexid/tracker/track_footage.h"
#include "input_error.h"
#include "option_checks.h"
#include "track_stereo.h"
#include "verbs.h"

namespace flexid::app {

namespace {

std::vector<double> parse_numbers(const std::string& text, size_t n, const std::string& option, const std::string& form) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0' || !std::isfinite(x))
      throw InputError(option, "'" + text + "' must be " + form);
    v.push_back(x);
  }
  if (v.size() != n) throw InputError(option, "'" + text + "' must be " + form);
  return v;
}

/// Progress on stderr, only when it is a terminal.
class Progress {
 public:
  Progress(bool wanted, long total) : on_(wanted && ::isatty(2)), total_(total), last_(std::chrono::steady_clock::now()) {}
  void update(long frame) {
    if (!on_ || (frame & 15) != 0) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    if (total_ > 0) {
      const int w = 30, filled = static_cast<int>(w * std::min(1.0, static_cast<double>(frame) / total_));
      std::fprintf(stderr, "\rflexid track: [%s%s] %3d%% frame %ld/%ld", std::string(filled, '#').c_str(),
                   std::string(w - filled, '.').c_str(), static_cast<int>(100.0 * frame / total_), frame, total_);
    } else {
      std::fprintf(stderr, "\rflexid track: frame %ld", frame);
    }
    std::fflush(stderr);
    shown_ = true;
  }
  void done() {
    if (shown_) std::fprintf(stderr, "\r\033[K");
  }

 private:
  bool on_, shown_ = false;
  long total_;
  std::chrono::steady_clock::time_point last_;
};

// World (x, y) of every found point (camera 1's ray meeting z = 0 for a perspective calibration);
// a ray that misses the plane is an InputError on the calibration, before anything is written.
std::vector<std::vector<cv::Point2d>> world_points(const tracker::Track& t, const tracker::CameraCalibration& cal, const std::string& file) {
  std::vector<std::vector<cv::Point2d>> w(t.rows.size());
  for (size_t i = 0; i < t.rows.size(); ++i)
    for (size_t k = 0; k < t.rows[i].size(); ++k) {
      const tracker::TrackPoint& p = t.rows[i][k];
      try {
        w[i].push_back(p.found ? cal.image_to_world(p.uv) : cv::Point2d());
      } catch (const std::invalid_argument& e) {
        throw InputError(file, "target " + std::to_string(k + 1) + " in frame " + std::to_string(i) + ": " + e.what());
      }
    }
  return w;
}

void write_csv(std::ostream& out, const tracker::Track& t, const std::vector<std::vector<cv::Point2d>>* world) {
  const int n = t.target_count();
  out << "frame,t_s,u_px,v_px,x_m,y_m,quality";
  for (int k = 2; k <= n; ++k) out << ",u" << k << "_px,v" << k << "_px,x" << k << "_m,y" << k << "_m,quality" << k;
  out << ",repeated\n";
  std::string line;
  char b[160];
  for (size_t i = 0; i < t.rows.size(); ++i) {
    std::snprintf(b, sizeof b, "%zu,%.9f", i, static_cast<double>(i) / t.fps);
    line = b;
    for (size_t k = 0; k < t.rows[i].size(); ++k) {
      const tracker::TrackPoint& p = t.rows[i][k];
      if (!p.found) {
        line += ",,,,,0";
        continue;
      }
      std::snprintf(b, sizeof b, ",%.5f,%.5f", p.uv.x, p.uv.y);
      line += b;
      if (world) {
        const cv::Point2d w = (*world)[i][k];
        std::snprintf(b, sizeof b, ",%.9f,%.9f", w.x == 0 ? 0.0 : w.x, w.y == 0 ? 0.0 : w.y);
      } else {
        std::snprintf(b, sizeof b, ",,");
      }
      line += b;
      std::snprintf(b, sizeof b, ",%.4f", p.quality);
      line += b;
    }
    line += i < t.repeated.size() && t.repeated[i] ? ",1\n" : ",0\n";
    out << line;
  }
}

}  // namespace

// The command line's options as the library's; InputError naming the option otherwise.
tracker::TrackingOptions tracking_options(const TrackArgs& a) {
  using namespace tracker;
  if (a.method != "target" && a.method != "template")
    throw InputError("--method", "'" + a.method + "' must be 'target' or 'template'");
  TrackingOptions o;
  o.method = a.method == "template" ? TrackingMethod::patch : TrackingMethod::target;
  DetectOptions& det = o.detect;
  if (a.polarity == "light") det.polarity = Polarity::light;
  else if (a.polarity == "dark") det.polarity = Polarity::dark;
  else if (a.polarity != "auto") throw InputError("--polarity", "'" + a.polarity + "' must be auto, light or dark");
  if (a.fps < 0 || !std::isfinite(a.fps)) throw InputError("--fps", "must be a positive number of frames per second");
  if (!(a.min_quality >= 0 && a.min_quality < 1)) throw InputError("--min-quality", "must be in [0, 1)");
  for (const std::string& s : a.seeds) {
    const auto v = parse_numbers(s, 2, "--seed", "U,V (pixels)");
    det.seeds.emplace_back(v[0], v[1]);
  }
  if (!a.roi.empty()) {
    const auto v = parse_numbers(a.roi, 4, "--roi", "X,Y,W,H (pixels, W and H positive)");
    if (!(v[2] > 0 && v[3] > 0)) throw InputError("--roi", "'" + a.roi + "' must be X,Y,W,H (pixels, W and H positive)");
    det.roi = cv::Rect(static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2]), static_cast<int>(v[3]));
  }
  if (a.targets < 1) throw InputError("--targets", "must be at least 1");
  if (!det.seeds.empty() && a.targets != 1 && static_cast<int>(det.seeds.size()) != a.targets)
    throw InputError("--seed", "give one --seed per target (" + std::to_string(a.targets) + ")");
  det.count = a.targets;
  if (a.method == "template" && det.seeds.empty()) throw InputError("--method template", "needs --seed U,V (one per patch)");
  o.tracker.min_quality = a.min_quality;
  o.patch_px = a.patch_px;
  o.partial = a.partial;
  return o;
}

// The library's errors as the command line tells them.
tracker::Track track_or_explain(const TrackArgs& a, const tracker::TrackingOptions& o) {
  using namespace tracker;
  FootageOptions fo;
  fo.fps_override = a.fps;
  fo.keep_colour = true;  // the tracker converts only what it looks at
  std::optional<Progress> progress;
  const auto on_frame = [&](long frame, long total) {
    if (!progress) progress.emplace(a.progress, total);
    progress->update(frame);
    if (a.on_frame) a.on_frame(frame, total);
  };
  try {
    Track t = track_footage(a.video, fo, o, on_frame);
    if (progress) progress->done();
    return t;
  } catch (const FootageError& e) {
    if (progress) progress->done();
    throw InputError(a.video, std::string(e.what()) + (e.frames_read() > 0 ? "; --partial writes the frames before the damage" : ""));
  } catch (const TrackingError& e) {
    if (e.reason() == TrackingError::Reason::no_frame_rate) throw InputError(a.video, "the footage carries no frame rate: give --fps F");
    throw InputError(a.video, o.detect.seeds.empty()
                                  ? "found " + std::to_string(e.found()) + " of " + std::to_string(e.wanted()) +
                                        " circular targets in the first frame (try --seed U,V, --roi X,Y,W,H or --polarity)"
                                  : "no circular target near a --seed point in the first frame (try --polarity or --method template)");
  } catch (const std::invalid_argument& e) {
    throw InputError(a.video, e.what());
  }
}

TrackResult track_to_csv(const TrackArgs& a) {
  if (!a.video2.empty()) return stereo_track_to_csv(a);
  if (a.target_diameter_m > 0)
    throw InputError("--target-diameter-m", "corrects the triangulation of two cameras; one footage path was given");
  if (a.target_ring_given)
    throw InputError("--target-ring", "describes the target of two cameras' oblique-disk correction; one footage path was given");
  const tracker::TrackingOptions options = tracking_options(a);
  std::optional<tracker::CameraCalibration> cal;
  if (!a.calibration.empty()) {
    cal = read_calibration(a.calibration);
    if (cal->cameras.size() == 2)
      throw InputError(a.calibration, "holds two cameras (a stereo pair): stereo tracking needs two footage paths, one per camera, "
                                      "and `flexid track` was given one; use a calibration with one camera for one video");
  }
  const tracker::Track t = track_or_explain(a, options);
  std::vector<std::vector<cv::Point2d>> world;
  if (cal) world = world_points(t, *cal, a.calibration);
  std::ostringstream csv;
  write_csv(csv, t, cal ? &world : nullptr);
  TrackResult r;
  r.csv = csv.str();
  std::ostringstream msg;
  msg << t.brief_report("flexid track: ");
  if (!t.damage.empty())
    msg << "\nflexid track: warning: " << a.video << ": " << t.damage << "; wrote the " << t.rows.size() << " frames before it (--partial)";
  r.summary = msg.str();
  return r;
}

void run_track(const TrackArgs& a) {
  const TrackResult r = track_to_csv(a);
  if (a.output.empty()) {
    std::cout << r.csv;
    std::cout.flush();
  } else {
    write_file_atomically(a.output, r.csv);
  }
  if (a.quiet) return;
  std::cerr << r.summary << (a.output.empty() ? "" : "\nflexid track: wrote " + a.output) << std::endl;
}

Verb add_track(CLI::App& app) {
  auto a = std::make_shared<TrackArgs>();
  CLI::App* cmd = app.add_subcommand("track", "Track the circular target (or a textured patch) in footage and write TRACK.csv");
  auto footage = std::make_shared<std::vector<std::string>>();
  cmd->add_option("video", *footage,
                  "a video file (.avi, .mp4, .mkv, ... via FFmpeg), a folder of numbered .png/.tif images (8 or 16 bit), "
                  "or a Photron .cih (+ .mraw); two (LEFT RIGHT) with a stereo calibration")
      ->required()
      ->expected(1, 2);
  cmd->add_option("--calibration", a->calibration,
                  "calibration.yaml (planar, optionally with camera_matrix/dist_coeffs; or one perspective camera under "
                  "'cameras:', x_m, y_m then where the pixel's ray meets the world plane z = 0)");
  cmd->add_option("--fps", a->fps, "frame rate, overriding the footage's (an image folder needs it, or a file 'fps' in the folder)")
      ->check(check::positive());
  cmd->add_option("-o,--output", a->output, "TRACK.csv (frame,t_s,u_px,v_px,x_m,y_m,quality,...,repeated); default: stdout");
  cmd->add_flag("--partial", a->partial, "on damaged footage, still write the frames read before the damage");
  cmd->add_option("--method", a->method, "target (a circular target, found automatically) or template (a patch at --seed)");
  cmd->add_option("--polarity", a->polarity, "auto, light (light disk, e.g. in a dark ring) or dark (dark dot on light)");
  cmd->add_option("--seed", a->seeds, "U,V: approximate first-frame position of a target (repeat for several)")
      ->allow_extra_args(false);  // one U,V per --seed: never swallow the video path
  cmd->add_option("--roi", a->roi, "X,Y,W,H: look for targets only in this first-frame rectangle");
  cmd->add_option("--targets", a->targets, "number of targets to follow (one column group each, sorted by u)")
      ->check(check::whole_at_least(1));
  cmd->add_option("--patch", a->patch_px, "template patch side in pixels for --method template (odd; default 21)")
      ->check(check::whole_at_least(5));
  cmd->add_option("--min-quality", a->min_quality, "quality below which a frame is reported lost (default 0.7)")
      ->check(check::number_in(0.0, 1.0, false, true));
  cmd->add_flag("--no-progress", [a](int64_t) { a->progress = false; }, "no progress bar");
  cmd->add_option("--target-diameter-m", a->target_diameter_m,
                  "two cameras: the target's outer diameter [m]; corrects each view for the oblique image of its disk "
                  "(the target lies in the world plane z = 0, normal +z)")
      ->check(check::positive());
  CLI::Option* ring =
      cmd->add_option("--target-ring", a->target_ring,
                      "two cameras, with --target-diameter-m: the target's ring width / outer radius, in [0, 1) (default 0.3; 0: a plain disk)")
          ->check(check::number_in(0.0, 1.0, false, true));
  return {cmd, [a, footage, ring] {
            a->target_ring_given = ring->count() > 0;
            a->video = footage->at(0);
            a->video2 = footage->size() > 1 ? footage->at(1) : "";
            run_track(*a);
          }};
}

}  // namespace flexid::app
