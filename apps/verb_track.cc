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
#include "flexid/tracker/tracker.h"
#include "input_error.h"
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

class AnyTracker {
 public:
  explicit AnyTracker(tracker::TargetTracker t) : target_(std::move(t)) {}
  explicit AnyTracker(tracker::PatchTracker p) : patch_(std::move(p)) {}
  tracker::TrackPoint track(const cv::Mat& f) { return target_ ? target_->track(f) : patch_->track(f); }

 private:
  std::optional<tracker::TargetTracker> target_;
  std::optional<tracker::PatchTracker> patch_;
};

struct Summary {
  long found = 0, low = 0;
  double qmin = 1.0;
  std::vector<std::pair<long, long>> lost;  // ranges [first, last]
};

void write_csv(std::ostream& out, const std::vector<std::vector<tracker::TrackPoint>>& rows, double fps,
               const std::optional<tracker::CameraCalibration>& cal, int n) {
  out << "frame,t_s,u_px,v_px,x_m,y_m,quality";
  for (int k = 2; k <= n; ++k) out << ",u" << k << "_px,v" << k << "_px,x" << k << "_m,y" << k << "_m,quality" << k;
  out << "\n";
  std::string line;
  char b[160];
  for (size_t i = 0; i < rows.size(); ++i) {
    std::snprintf(b, sizeof b, "%zu,%.9f", i, static_cast<double>(i) / fps);
    line = b;
    for (const tracker::TrackPoint& p : rows[i]) {
      if (!p.found) {
        line += ",,,,,0";
        continue;
      }
      std::snprintf(b, sizeof b, ",%.5f,%.5f", p.uv.x, p.uv.y);
      line += b;
      if (cal) {
        const cv::Point2d w = cal->image_to_world(p.uv);
        std::snprintf(b, sizeof b, ",%.9f,%.9f", w.x == 0 ? 0.0 : w.x, w.y == 0 ? 0.0 : w.y);
      } else {
        std::snprintf(b, sizeof b, ",,");
      }
      line += b;
      std::snprintf(b, sizeof b, ",%.4f", p.quality);
      line += b;
    }
    line += '\n';
    out << line;
  }
}

}  // namespace

void run_track(const TrackArgs& a) {
  using namespace tracker;
  if (a.method != "target" && a.method != "template")
    throw InputError("--method", "'" + a.method + "' must be 'target' or 'template'");
  Polarity pol = Polarity::automatic;
  if (a.polarity == "light") pol = Polarity::light;
  else if (a.polarity == "dark") pol = Polarity::dark;
  else if (a.polarity != "auto") throw InputError("--polarity", "'" + a.polarity + "' must be auto, light or dark");
  if (a.fps < 0 || !std::isfinite(a.fps)) throw InputError("--fps", "must be a positive number of frames per second");
  if (!(a.min_quality >= 0 && a.min_quality < 1)) throw InputError("--min-quality", "must be in [0, 1)");
  DetectOptions det;
  det.polarity = pol;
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
  const int n = det.seeds.empty() ? a.targets : static_cast<int>(det.seeds.size());
  det.count = n;
  if (a.method == "template" && det.seeds.empty()) throw InputError("--method template", "needs --seed U,V (one per patch)");

  std::optional<CameraCalibration> cal;
  if (!a.calibration.empty()) cal = read_calibration(a.calibration);

  std::unique_ptr<FootageReader> reader;
  try {
    FootageOptions fo;
    fo.fps_override = a.fps;
    fo.keep_colour = true;  // the tracker converts only what it looks at
    reader = open_footage(a.video, fo);
  } catch (const FootageError& e) {
    throw InputError(a.video, e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(a.video, e.what());
  }
  const FootageInfo info = reader->info();
  if (!(info.fps > 0)) throw InputError(a.video, "the footage carries no frame rate: give --fps F");
  reader = prefetch(std::move(reader));

  TrackerOptions topt;
  topt.min_quality = a.min_quality;
  std::vector<AnyTracker> trackers;
  std::vector<std::vector<TrackPoint>> rows;
  if (info.frame_count > 0) rows.reserve(static_cast<size_t>(info.frame_count));
  Progress progress(a.progress, info.frame_count);
  std::string damage;
  cv::Mat frame;
  try {
    while (reader->read(frame)) {
      if (trackers.empty()) {
        try {
          if (a.method == "template") {
            for (const cv::Point2d& s : det.seeds) trackers.emplace_back(PatchTracker(frame, s, a.patch_px, topt));
          } else {
            const auto found = detect_targets(frame, det);
            if (found.size() < static_cast<size_t>(n))
              throw InputError(a.video, det.seeds.empty()
                                            ? "found " + std::to_string(found.size()) + " of " + std::to_string(n) +
                                                  " circular targets in the first frame (try --seed U,V, --roi X,Y,W,H or --polarity)"
                                            : "no circular target near a --seed point in the first frame (try --polarity or --method template)");
            for (const Detection& d : found) trackers.emplace_back(TargetTracker(d, topt));
          }
        } catch (const std::invalid_argument& e) {
          throw InputError(a.video, e.what());
        }
      }
      std::vector<TrackPoint> row;
      for (AnyTracker& t : trackers) row.push_back(t.track(frame));
      rows.push_back(std::move(row));
      progress.update(static_cast<long>(rows.size()));
    }
  } catch (const FootageError& e) {
    progress.done();
    if (!a.partial || rows.empty())
      throw InputError(a.video, std::string(e.what()) + (rows.empty() ? "" : "; --partial writes the frames before the damage"));
    damage = e.what();
  }
  progress.done();
  if (rows.empty()) throw InputError(a.video, "holds no frames");

  if (a.output.empty()) {
    write_csv(std::cout, rows, info.fps, cal, n);
    std::cout.flush();
  } else {
    AtomicFile f(a.output);
    write_csv(f.stream(), rows, info.fps, cal, n);
    f.commit();
  }
  if (a.quiet) return;
  std::ostringstream msg;
  msg << "flexid track: " << rows.size() << " frames at " << info.fps << " fps (" << info.fps_source << "), " << info.format;
  for (const std::string& note : info.notes) msg << "\nflexid track: note: " << note;
  for (int k = 0; k < n; ++k) {
    Summary s;
    for (size_t i = 0; i < rows.size(); ++i) {
      const TrackPoint& p = rows[i][static_cast<size_t>(k)];
      if (p.found) {
        ++s.found;
        s.qmin = std::min(s.qmin, p.quality);
        if (p.quality < 0.9) ++s.low;
      } else if (!s.lost.empty() && s.lost.back().second + 1 == static_cast<long>(i)) {
        s.lost.back().second = static_cast<long>(i);
      } else {
        s.lost.emplace_back(static_cast<long>(i), static_cast<long>(i));
      }
    }
    msg << "\nflexid track: target " << k + 1 << ": found in " << s.found << " of " << rows.size() << " frames";
    if (s.found) msg << ", lowest quality " << s.qmin << ", " << s.low << " frames below 0.9";
    if (!s.lost.empty()) {
      msg << "; lost in frames";
      for (size_t j = 0; j < s.lost.size() && j < 8; ++j)
        msg << (j ? ", " : " ") << s.lost[j].first << (s.lost[j].second > s.lost[j].first ? "-" + std::to_string(s.lost[j].second) : "");
      if (s.lost.size() > 8) msg << ", ... (" << s.lost.size() << " runs)";
    }
  }
  if (!damage.empty()) msg << "\nflexid track: warning: " << a.video << ": " << damage << "; wrote the " << rows.size() << " frames before it (--partial)";
  if (!a.output.empty()) msg << "\nflexid track: wrote " << a.output;
  std::cerr << msg.str() << std::endl;
}

Verb add_track(CLI::App& app) {
  auto a = std::make_shared<TrackArgs>();
  CLI::App* cmd = app.add_subcommand("track", "Track the circular target (or a textured patch) in footage and write TRACK.csv");
  cmd->add_option("video", a->video,
                  "a video file (.avi, .mp4, .mkv, ... via FFmpeg), a folder of numbered .png/.tif images (8 or 16 bit), "
                  "or a Photron .cih (+ .mraw)")
      ->required();
  cmd->add_option("--calibration", a->calibration, "calibration.yaml (planar, optionally with camera_matrix/dist_coeffs)");
  cmd->add_option("--fps", a->fps, "frame rate, overriding the footage's (an image folder needs it, or a file 'fps' in the folder)");
  cmd->add_option("-o,--output", a->output, "TRACK.csv (frame,t_s,u_px,v_px,x_m,y_m,quality); default: stdout");
  cmd->add_flag("--partial", a->partial, "on damaged footage, still write the frames read before the damage");
  cmd->add_option("--method", a->method, "target (a circular target, found automatically) or template (a patch at --seed)");
  cmd->add_option("--polarity", a->polarity, "auto, light (light disk, e.g. in a dark ring) or dark (dark dot on light)");
  cmd->add_option("--seed", a->seeds, "U,V: approximate first-frame position of a target (repeat for several)")
      ->allow_extra_args(false);  // one U,V per --seed: never swallow the video path
  cmd->add_option("--roi", a->roi, "X,Y,W,H: look for targets only in this first-frame rectangle");
  cmd->add_option("--targets", a->targets, "number of targets to follow (one column group each, sorted by u)");
  cmd->add_option("--patch", a->patch_px, "template patch side in pixels for --method template (odd; default 21)");
  cmd->add_option("--min-quality", a->min_quality, "quality below which a frame is reported lost (default 0.7)");
  cmd->add_flag("--no-progress", [a](int64_t) { a->progress = false; }, "no progress bar");
  return {cmd, [a] { run_track(*a); }};
}

}  // namespace flexid::app
