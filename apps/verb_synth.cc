// flexid synth EXP.yaml --calibration CAL.yaml -o VIDEO [--truth TRUTH.csv]: renders what a
// high-speed camera would film of the simulated experiment, beam or plate (structure_geometry.h: the
// ANCF centreline at its real width or the plate's surface, the clamp, the tip body, the target on
// the marker), through the calibration's planar map or its perspective camera, motion-blurred over
// the exposure.
#include "verb_synth.h"

#include <algorithm>
#include <chrono>
#include <cmath>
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

// The calibration synth renders through: planar (its lens comes from --k1/--k2) or one perspective camera.
tracker::CameraCalibration read_synth_calibration(const std::string& file, const SynthArgs& a) {
  const tracker::CameraCalibration c = read_calibration(file);
  if (c.is_perspective()) {
    if (c.cameras.size() != 1)
      throw InputError(file, "synth renders one camera; this calibration has " + std::to_string(c.cameras.size()));
    if (a.k1 != 0.0 || a.k2 != 0.0)
      throw InputError(file, "a perspective camera brings its own lens (dist_coeffs): leave --k1/--k2 at 0");
    return c;
  }
  if (c.lens)
    throw InputError(file, "synth renders lens distortion from --k1/--k2 (and prints the camera_matrix and "
                           "dist_coeffs to put here); give it a calibration without camera_matrix/dist_coeffs");
  return c;
}

// At most this many frames (1000 s at 10 kHz): more is a mistake in --fps or the duration.
constexpr long kMaxSynthFrames = 10'000'000;

tracker::RenderOptions render_options(const SynthArgs& a, const tracker::CameraCalibration& cal) {
  tracker::RenderOptions ro;
  ro.size = {a.width, a.height};
  if (cal.is_perspective() && cal.cameras.front().image_size.area() > 0 && !a.size_given)
    ro.size = cal.cameras.front().image_size;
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
  ro.seed = a.seed;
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
}

// One frame's exposure instants and the exposure-averaged marker (footage pixel, world point).
struct Exposure {
  std::vector<tracker::RenderScene> scenes;
  cv::Point2d uv{0, 0};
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

template <class Model>
Exposure expose(const Model& model, const Simulated& sim, const SceneCamera& camera, const SynthArgs& a, double t,
                double exposure) {
  Exposure e;
  const GeometryLook look{a.tip_length_m, a.tip_height_m, a.tip_depth_m};
  const TargetLook target{a.target_diameter_m, a.target_ring};
  for (int m = 0; m < a.subframes; ++m) {
    // The exposure is centred on the frame's time stamp; before the release the structure is held.
    const double tm = std::max(0.0, t + exposure * ((m + 0.5) / a.subframes - 0.5));
    const StructureGeometry g = structure_geometry(model, shape_at(sim.t_s, sim.shapes, tm), look);
    e.scenes.push_back(camera.scene(g, target));
    e.xyz += g.target.origin_m;
    e.uv += camera.footage_pixel(g.target.origin_m);
  }
  e.uv /= a.subframes;
  e.xyz /= a.subframes;
  return e;
}

std::string summary_line(const SynthArgs& a, long frames, const tracker::FootageWriter& writer,
                         const tracker::FrameRenderer& renderer, const Simulated& sim, double sim_s, double ren_s) {
  std::ostringstream msg;
  const cv::Size size = renderer.options().size;
  msg << "flexid synth: " << frames << " frames " << size.width << "x" << size.height << " at " << a.fps << " fps, "
      << writer.format() << " -> " << a.output << "; simulation " << sim.summary.brief_report() << " in "
      << std::round(sim_s * 10) / 10 << " s, rendering " << std::round(ren_s * 10) / 10 << " s ("
      << std::round(frames / std::max(ren_s, 1e-9)) << " frames/s)";
  if (a.k1 != 0.0 || a.k2 != 0.0) {
    const cv::Matx33d K = renderer.camera_matrix();
    msg << "; lens: camera_matrix [[" << K(0, 0) << ",0," << K(0, 2) << "],[0," << K(1, 1) << "," << K(1, 2)
        << "],[0,0,1]] dist_coeffs [" << a.k1 << "," << a.k2 << ",0,0,0]";
  }
  return msg.str();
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
  std::unique_ptr<tracker::FrameRenderer> renderer;
  try {
    renderer = std::make_unique<tracker::FrameRenderer>(render_options(a, cal));
  } catch (const std::invalid_argument& e) {
    throw InputError("flexid synth", e.what());
  }
  const Model model(ex.structure);
  const Simulated sim = simulate(ex, model, file);  // once; every exposure instant is interpolated
  const auto simulated = Clock::now();
  const double exposure = a.exposure_s < 0.0 ? 0.5 / a.fps : a.exposure_s;
  const long frames = static_cast<long>(std::floor((sim.t_s.back() - 0.5 * exposure) * a.fps + 1e-9)) + 1;
  if (frames < 1) throw InputError("flexid synth", "the simulation is shorter than one frame");
  const SceneCamera camera(cal, [&](cv::Point2d p) { return renderer->distort(p); });
  std::unique_ptr<tracker::FootageWriter> writer;
  try {
    writer = std::make_unique<tracker::FootageWriter>(a.output, a.fps, renderer->options().size, a.bit_depth);
  } catch (const std::exception& e) {
    throw InputError(a.output, e.what());
  }
  std::unique_ptr<AtomicFile> truth;
  if (!a.truth.empty()) {
    truth = std::make_unique<AtomicFile>(a.truth);
    truth->stream() << "frame,t_s,u_px,v_px,x_m,y_m" << (Model::kDim == 3 ? ",z_m" : "") << "\n";
  }
  char line[240];
  for (long k = 0; k < frames; ++k) {
    const double t = static_cast<double>(k) / a.fps;
    const Exposure e = expose(model, sim, camera, a, t, exposure);
    writer->write(renderer->render(e.scenes, k, t));
    if (!truth) continue;
    std::snprintf(line, sizeof line, "%ld,%.9f,%.6f,%.6f,%.9e,%.9e", k, t, e.uv.x, e.uv.y, e.xyz.x(), e.xyz.y());
    truth->stream() << line;
    if (Model::kDim == 3) {
      std::snprintf(line, sizeof line, ",%.9e", e.xyz.z());
      truth->stream() << line;
    }
    truth->stream() << "\n";
  }
  try {
    writer->commit();
  } catch (const std::exception& e) {
    throw InputError(a.output, e.what());
  }
  if (truth) truth->commit();
  const double sim_s = std::chrono::duration<double>(simulated - start).count();
  const double ren_s = std::chrono::duration<double>(Clock::now() - simulated).count();
  if (!a.quiet) std::cerr << summary_line(a, frames, *writer, *renderer, sim, sim_s, ren_s) << std::endl;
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
                  "calibration.yaml: planar (origin_px, metres_per_px, x_axis_deg) or one perspective camera (cameras:)")
      ->required();
  cmd->add_option("-o,--output", a->output,
                  "VIDEO: .avi (Motion JPEG), .mkv (FFV1), .mp4 (H.264) or a folder path ending in '/' (PNG)")
      ->required();
  cmd->add_option("--truth", a->truth, "TRUTH.csv: frame,t_s,u_px,v_px,x_m,y_m (+ z_m for a plate): the exposure-averaged target centre");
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
  cmd->add_option("--seed", a->seed, "noise seed")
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
  return {cmd, [a, width, height] {
            a->size_given = width->count() > 0 || height->count() > 0;
            run_synth(*a);
          }};
}

}  // namespace flexid::app
