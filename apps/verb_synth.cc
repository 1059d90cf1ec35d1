// flexid synth EXP.yaml --calibration CAL.yaml -o VIDEO [--truth TRUTH.csv]: renders what a
// high-speed camera would film of the simulated experiment, beam or plate (structure_geometry.h: the
// ANCF centreline at its real width or the plate's surface, the clamp, the tip body, the target on
// the marker), through the calibration's planar map or its perspective camera, motion-blurred over
// the exposure. With a stereo calibration and -o LEFT RIGHT, both cameras film the same instants.
#include "verb_synth.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "atomic_file.h"
#include "calibration_yaml.h"
#include "experiment_yaml.h"
#include "flexid/ancf/errors.h"
#include "flexid/ancf/simulate.h"
#include "flexid/tracker/render.h"
#include "flexid/tracker/video_writer.h"
#include "input_error.h"
#include "resource_limits.h"
#include "option_checks.h"
#include "scene_camera.h"
#include "verbs.h"

namespace flexid::app {

namespace {

using Clock = std::chrono::steady_clock;

// The shape q at time t, linear between the simulation's output steps (held before 0 and after the end).
Eigen::VectorXd shape_at(const std::vector<double>& t_s, const std::vector<Eigen::VectorXd>& q, double t) {
  if (t <= t_s.front()) return q.front();
  if (t >= t_s.back()) return q.back();
  const size_t k = static_cast<size_t>(std::upper_bound(t_s.begin(), t_s.end(), t) - t_s.begin());
  const double a = (t - t_s[k - 1]) / (t_s[k] - t_s[k - 1]);
  return (1.0 - a) * q[k - 1] + a * q[k];
}

// The calibration synth renders through: planar (its lens comes from --k1/--k2), one perspective
// camera for one output, or a stereo pair for two (-o LEFT RIGHT).
tracker::CameraCalibration read_synth_calibration(const std::string& file, const SynthArgs& a) {
  const tracker::CameraCalibration c = read_calibration(file);
  const size_t views = a.output2.empty() ? 1 : 2;
  if (views == 2 && c.cameras.size() != 2)
    throw InputError(file, std::string("holds ") + (c.cameras.empty() ? "a planar calibration" : "one camera") +
                               ", and synth was given two outputs (-o LEFT RIGHT): two views need a stereo calibration "
                               "('cameras:' with two entries)");
  if (views == 1 && c.cameras.size() == 2)
    throw InputError(file, "holds two cameras (a stereo pair), and synth was given one output: give one per camera, "
                           "-o LEFT.avi RIGHT.avi");
  if (c.is_perspective()) {
    if (a.k1 != 0.0 || a.k2 != 0.0)
      throw InputError(file, "a perspective camera brings its own lens (dist_coeffs): leave --k1/--k2 at 0");
    return c;
  }
  if (c.lens)
    throw InputError(file, "synth renders lens distortion from --k1/--k2 (and prints the camera_matrix and "
                           "dist_coeffs to put here); give it a calibration without camera_matrix/dist_coeffs");
  return c;
}

// Camera 2's noise seed: another stream than camera 1's (the renderer's noise depends on the seed
// and the frame index only), the same for the same --seed.
constexpr uint64_t kSecondViewSeedOffset = 0x9E3779B97F4A7C15ull;

// At most this many frames (1000 s at 10 kHz): more is a mistake in --fps or the duration.
constexpr long kMaxSynthFrames = 10'000'000;

// The renderer of camera `view` (0 or 1): its image size, and its own noise seed.
tracker::RenderOptions render_options(const SynthArgs& a, const tracker::CameraCalibration& cal, size_t view) {
  tracker::RenderOptions ro;
  ro.size = {a.width, a.height};
  if (cal.is_perspective() && cal.cameras[view].image_size.area() > 0 && !a.size_given)
    ro.size = cal.cameras[view].image_size;
  ro.supersample = a.supersample;
  // The renderer's buffers: six float images at the supersampled size, four double ones at the frame's.
  const double pixels = static_cast<double>(ro.size.width) * ro.size.height, ss = a.supersample;
  require_memory(a.size_given ? "--width" : (cal.is_perspective() ? "--calibration" : "--width"), 0,
                 pixels * (ss * ss * 6 * 4 + 4 * 8),
                 std::to_string(ro.size.width) + "x" + std::to_string(ro.size.height) + " px frames at --supersample " +
                     std::to_string(a.supersample) + ": rendering");
  ro.background_level = a.background;
  ro.read_noise = a.read_noise;
  ro.shot_noise = a.shot_noise;
  ro.flicker_amplitude = a.flicker;
  ro.flicker_hz = a.flicker_hz;
  ro.k1 = a.k1;
  ro.k2 = a.k2;
  ro.bit_depth = a.bit_depth;
  ro.seed = view == 0 ? a.seed : a.seed + kSecondViewSeedOffset;
  return ro;
}

void check_args(const SynthArgs& a) {
  auto bad = [](const std::string& what) { throw InputError("flexid synth", what); };
  if (!(a.fps > 0.0)) bad("--fps must be positive");
  if (a.subframes < 1 || a.subframes > 64) bad("--subframes must be 1 to 64");
  if (!(a.target_diameter_m > 0.0 && a.target_ring > 0.0 && a.target_ring < 1.0))
    bad("--target-diameter-m must be positive and --target-ring in (0, 1)");
  const double exposure = a.exposure_s < 0.0 ? 0.5 / a.fps : a.exposure_s;
  if (!(exposure >= 0.0 && exposure <= 1.0 / a.fps)) bad("--exposure-s must be in [0, 1/fps]");
  if (!a.output2.empty() && a.output2 == a.output)
    throw InputError("-o", "the two views need two outputs, not " + a.output + " twice");
}

// One frame's exposure instants in every view and the exposure-averaged marker (each view's footage
// pixel, the world point).
struct Exposure {
  std::vector<std::vector<tracker::RenderScene>> scenes;  ///< per view, per instant
  std::vector<cv::Point2d> uv;                            ///< per view
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
};

struct Simulated {
  std::vector<double> t_s;
  std::vector<Eigen::VectorXd> shapes;
  ancf::IntegratorSummary summary;
};

template <class Model>
Simulated simulate(const ancf::Experiment<Model>& ex, const Model& model, const std::string& file) {
  Simulated s;
  try {
    s.t_s = ancf::simulate_marker(model, ex, model.nominal_parameters(), &s.summary, &s.shapes).t_s;
  } catch (const ancf::SimulationError& e) {
    throw InputError(file, e.what());
  }
  return s;
}

// One camera of the footage: what it films, how it renders, where its frames go.
struct View {
  std::unique_ptr<tracker::FrameRenderer> renderer;
  std::unique_ptr<SceneCamera> camera;
  std::unique_ptr<tracker::FootageWriter> writer;
  std::string output;
};

template <class Model>
Exposure expose(const Model& model, const Simulated& sim, const std::vector<View>& views, const SynthArgs& a, double t,
                double exposure) {
  Exposure e;
  e.scenes.resize(views.size());
  e.uv.assign(views.size(), cv::Point2d(0, 0));
  const GeometryLook look{a.tip_length_m, a.tip_height_m, a.tip_depth_m};
  const TargetLook target{a.target_diameter_m, a.target_ring};
  for (int m = 0; m < a.subframes; ++m) {
    // The exposure is centred on the frame's time stamp; before the release the structure is held.
    const double tm = std::max(0.0, t + exposure * ((m + 0.5) / a.subframes - 0.5));
    const StructureGeometry g = structure_geometry(model, shape_at(sim.t_s, sim.shapes, tm), look);
    e.xyz += g.target.origin_m;
    for (size_t v = 0; v < views.size(); ++v) {
      e.scenes[v].push_back(views[v].camera->scene(g, target));
      e.uv[v] += views[v].camera->footage_pixel(g.target.origin_m);
    }
  }
  for (cv::Point2d& uv : e.uv) uv /= a.subframes;
  e.xyz /= a.subframes;
  return e;
}

// The renderer, the scene camera and the footage writer of each view (1 or 2); InputError naming
// the option or the output.
std::vector<View> open_views(const SynthArgs& a, const tracker::CameraCalibration& cal) {
  std::vector<View> views(a.output2.empty() ? 1 : 2);
  for (size_t k = 0; k < views.size(); ++k) {
    View& v = views[k];
    v.output = k == 0 ? a.output : a.output2;
    try {
      v.renderer = std::make_unique<tracker::FrameRenderer>(render_options(a, cal, k));
    } catch (const std::invalid_argument& e) {
      throw InputError("flexid synth", e.what());
    }
    const tracker::FrameRenderer* r = v.renderer.get();
    v.camera = std::make_unique<SceneCamera>(cal, [r](cv::Point2d p) { return r->distort(p); }, k);
  }
  for (View& v : views) {  // only once every renderer could be made
    try {
      v.writer = std::make_unique<tracker::FootageWriter>(v.output, a.fps, v.renderer->options().size, a.bit_depth);
    } catch (const std::exception& e) {
      throw InputError(v.output, e.what());
    }
  }
  return views;
}

// TRUTH.csv's header: camera 1's pixel and the world point; z_m for a plate or two cameras; camera 2's pixel.
std::string truth_header(bool three_d, bool stereo) {
  return std::string("frame,t_s,u_px,v_px,x_m,y_m") + (three_d ? ",z_m" : "") + (stereo ? ",u2_px,v2_px" : "") + "\n";
}

std::string truth_row(long k, double t, const Exposure& e, bool three_d) {
  char line[320];
  int n = std::snprintf(line, sizeof line, "%ld,%.9f,%.6f,%.6f,%.9e,%.9e", k, t, e.uv[0].x, e.uv[0].y, e.xyz.x(), e.xyz.y());
  if (three_d) n += std::snprintf(line + n, sizeof line - n, ",%.9e", e.xyz.z());
  if (e.uv.size() > 1) n += std::snprintf(line + n, sizeof line - n, ",%.6f,%.6f", e.uv[1].x, e.uv[1].y);
  return std::string(line) + "\n";
}

std::string summary_line(const SynthArgs& a, long frames, const std::vector<View>& views, const Simulated& sim, double sim_s,
                         double ren_s) {
  std::ostringstream msg;
  const tracker::FrameRenderer& renderer = *views.front().renderer;
  msg << "flexid synth: " << frames << " frames";
  for (const View& v : views) {
    const cv::Size size = v.renderer->options().size;
    msg << (&v == &views.front() ? " " : ", ") << size.width << "x" << size.height << " " << v.writer->format() << " -> " << v.output;
  }
  msg << " at " << a.fps << " fps; simulation " << sim.summary.brief_report() << " in "
      << std::round(sim_s * 10) / 10 << " s, rendering " << std::round(ren_s * 10) / 10 << " s ("
      << std::round(frames / std::max(ren_s, 1e-9)) << " frames/s)";
  if (a.k1 != 0.0 || a.k2 != 0.0) {
    const cv::Matx33d K = renderer.camera_matrix();
    msg << "; lens: camera_matrix [[" << K(0, 0) << ",0," << K(0, 2) << "],[0," << K(1, 1) << "," << K(1, 2)
        << "],[0,0,1]] dist_coeffs [" << a.k1 << "," << a.k2 << ",0,0,0]";
  }
  return msg.str();
}

// Every frame of every view and, with --truth, its row; then the footage and the truth committed
// (each appears whole or not at all).
template <class Model>
void render_footage(const Model& model, const Simulated& sim, const SynthArgs& a, double exposure, long frames,
                    std::vector<View>* views) {
  const bool three_d = Model::kDim == 3 || views->size() == 2;
  std::unique_ptr<AtomicFile> truth;
  if (!a.truth.empty()) {
    truth = std::make_unique<AtomicFile>(a.truth);
    truth->stream() << truth_header(three_d, views->size() == 2);
  }
  for (long k = 0; k < frames; ++k) {
    const double t = static_cast<double>(k) / a.fps;
    const Exposure e = expose(model, sim, *views, a, t, exposure);
    for (size_t v = 0; v < views->size(); ++v) (*views)[v].writer->write((*views)[v].renderer->render(e.scenes[v], k, t));
    if (truth) truth->stream() << truth_row(k, t, e, three_d);
  }
  for (View& v : *views) {
    try {
      v.writer->commit();
    } catch (const std::exception& e) {
      throw InputError(v.output, e.what());
    }
  }
  if (truth) truth->commit();
}

template <class Model>
void synth_experiment(ancf::Experiment<Model> ex, const tracker::CameraCalibration& cal, const SynthArgs& a,
                      const std::string& file) {
  const auto start = Clock::now();
  if (a.duration_s > 0.0) {
    ex.simulation.duration_s = a.duration_s;
    const double steps = a.duration_s / ex.simulation.integrator.step_s;
    char what[160];
    std::snprintf(what, sizeof what, "the simulation of %g s in steps of simulation.step_s (%.3g steps)", a.duration_s, steps);
    require_memory("--duration-s", 0, steps * kBytesPerSimulatedStep, what);
  }
  // Frames before anything is simulated (the exposure only shortens the count).
  const double frames_planned = std::floor(ex.simulation.duration_s * a.fps) + 1;
  if (frames_planned > static_cast<double>(kMaxSynthFrames)) {
    char what[200];
    std::snprintf(what, sizeof what, "%.3g frames (the duration %g s x --fps %g) are more than the %ld synth writes; shorten the footage "
                  "(--duration-s) or lower --fps", frames_planned, ex.simulation.duration_s, a.fps, kMaxSynthFrames);
    throw InputError("--fps", what);
  }
  std::vector<View> views = open_views(a, cal);
  const Model model(ex.structure);
  const Simulated sim = simulate(ex, model, file);  // once; every exposure instant is interpolated
  const auto simulated = Clock::now();
  const double exposure = a.exposure_s < 0.0 ? 0.5 / a.fps : a.exposure_s;
  const long frames = static_cast<long>(std::floor((sim.t_s.back() - 0.5 * exposure) * a.fps + 1e-9)) + 1;
  if (frames < 1) throw InputError("flexid synth", "the simulation is shorter than one frame");
  render_footage(model, sim, a, exposure, frames, &views);
  const double sim_s = std::chrono::duration<double>(simulated - start).count();
  const double ren_s = std::chrono::duration<double>(Clock::now() - simulated).count();
  if (!a.quiet) std::cerr << summary_line(a, frames, views, sim, sim_s, ren_s) << std::endl;
}

}  // namespace

void run_synth(const SynthArgs& a) {
  const ExperimentFile ex = read_experiment_file(a.experiment);
  const tracker::CameraCalibration cal = read_synth_calibration(a.calibration, a);
  check_args(a);
  std::visit([&](const auto& e) { synth_experiment(e, cal, a, a.experiment); }, ex.experiment);
}

Verb add_synth(CLI::App& app) {
  auto a = std::make_shared<SynthArgs>();
  CLI::App* cmd = app.add_subcommand("synth", "Render synthetic high-speed footage of a simulated experiment");
  cmd->add_option("experiment", a->experiment, "experiment.yaml")->required();
  cmd->add_option("--calibration", a->calibration,
                  "calibration.yaml: planar (origin_px, metres_per_px, x_axis_deg), one perspective camera (cameras:), or "
                  "two (a stereo pair, with two outputs)")
      ->required();
  auto outputs = std::make_shared<std::vector<std::string>>();
  cmd->add_option("-o,--output", *outputs,
                  "VIDEO: .avi (Motion JPEG), .mkv (FFV1), .mp4 (H.264) or a folder path ending in '/' (PNG); two "
                  "(LEFT RIGHT, one per camera) with a stereo calibration")
      ->required()
      ->expected(1, 2);
  cmd->add_option("--truth", a->truth,
                  "TRUTH.csv: frame,t_s,u_px,v_px,x_m,y_m (+ z_m for a plate or two cameras, + u2_px,v2_px for two "
                  "cameras): the exposure-averaged target centre");
  cmd->add_option("--fps", a->fps, "frame rate [1/s]")
      ->capture_default_str()
      ->check(check::positive());
  CLI::Option* width =
      cmd->add_option("--width", a->width, "frame width [px] (default: a perspective camera's image_size_px, else 640)")
          ->check(check::whole_in(8, 8192));
  CLI::Option* height = cmd->add_option("--height", a->height, "frame height [px] (default: the camera's, else 480)")
                            ->check(check::whole_in(8, 8192));
  cmd->add_option("--exposure-s", a->exposure_s, "exposure time [s] (default: half the frame interval)")
      ->check(check::non_negative());
  cmd->add_option("--subframes", a->subframes, "instants averaged over the exposure")
      ->capture_default_str()
      ->check(check::whole_in(1, 64));
  cmd->add_option("--supersample", a->supersample, "samples per pixel each way")
      ->capture_default_str()
      ->check(check::whole_in(1, 16));
  cmd->add_option("--duration-s", a->duration_s, "footage length [s] (default: the experiment's duration)")
      ->check(check::positive());
  cmd->add_option("--background", a->background, "background brightness [0..1]")
      ->capture_default_str()
      ->check(check::number_in(0.0, 1.0));
  cmd->add_option("--read-noise", a->read_noise, "sensor read noise, sigma in full-scale units")
      ->capture_default_str()
      ->check(check::number_in(0.0, 1.0, false, true));
  cmd->add_option("--shot-noise", a->shot_noise, "shot noise: sigma^2 += shot^2 * intensity")
      ->capture_default_str()
      ->check(check::number_in(0.0, 1.0, false, true));
  cmd->add_option("--flicker", a->flicker, "illumination flicker amplitude [0..1)")
      ->capture_default_str()
      ->check(check::number_in(0.0, 1.0, false, true));
  cmd->add_option("--flicker-hz", a->flicker_hz, "flicker frequency [Hz]")
      ->capture_default_str()
      ->check(check::non_negative());
  cmd->add_option("--k1", a->k1, "radial lens distortion k1 (OpenCV model, f = image width)")
      ->capture_default_str()
      ->check(check::number_in(-1.0, 1.0, true, true));
  cmd->add_option("--k2", a->k2, "radial lens distortion k2")
      ->capture_default_str()
      ->check(check::number_in(-1.0, 1.0, true, true));
  cmd->add_option("--bit-depth", a->bit_depth, "8 or 16 (16: PNG folder only)")
      ->capture_default_str()
      ->check(check::one_of({8, 16}));
  cmd->add_option("--seed", a->seed, "noise seed (camera 2's noise is another stream of the same seed)")
      ->capture_default_str()
      ->check(check::whole_at_least(0));
  cmd->add_option("--target-diameter-m", a->target_diameter_m, "target outer diameter [m]")
      ->capture_default_str()
      ->check(check::positive());
  cmd->add_option("--target-ring", a->target_ring, "dark ring width / outer radius")
      ->capture_default_str()
      ->check(check::number_in(0.0, 1.0, true, true));
  cmd->add_option("--tip-length-m", a->tip_length_m, "tip body drawn: length along the tip tangent [m]")
      ->capture_default_str()
      ->check(check::positive());
  cmd->add_option("--tip-height-m", a->tip_height_m, "tip body drawn: height along the tip normal [m]")
      ->capture_default_str()
      ->check(check::positive());
  cmd->add_option("--tip-depth-m", a->tip_depth_m, "a plate's tip body drawn: depth across the plate [m]")
      ->capture_default_str()
      ->check(check::positive());
  cmd->add_flag("-q,--quiet", a->quiet, "no summary line on stderr");
  return {cmd, [a, width, height, outputs] {
            a->output = outputs->at(0);
            a->output2 = outputs->size() > 1 ? outputs->at(1) : "";
            a->size_given = width->count() > 0 || height->count() > 0;
            run_synth(*a);
          }};
}

}  // namespace flexid::app
