// flexid synth EXP.yaml --calibration CAL.yaml -o VIDEO [--truth TRUTH.csv]: renders what a
// high-speed camera would film of the simulated experiment (the ANCF centreline at its real width,
// the clamp, the tip body, the target at the marker point), motion-blurred over the exposure.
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
#include "flexid/ancf/experiment.h"
#include "flexid/tracker/render.h"
#include "flexid/tracker/video_writer.h"
#include "input_error.h"
#include "verbs.h"

namespace flexid::app {

tracker::PlanarCalibration read_planar_calibration(const std::string& file) {
  const tracker::CameraCalibration c = read_calibration(file);
  if (c.is_perspective())
    throw InputError(file, "synth renders through the planar form (origin_px, metres_per_px, x_axis_deg); "
                           "a calibration with 'cameras:' is not supported by synth yet");
  if (c.lens)
    throw InputError(file, "synth renders lens distortion from --k1/--k2 (and prints the camera_matrix and "
                           "dist_coeffs to put here); give it a calibration without camera_matrix/dist_coeffs");
  return c.planar;
}

namespace {

using Clock = std::chrono::steady_clock;

cv::Point2d to_cv(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

// The shape q at time t, linear between the simulation's output steps (held before 0 and after the end).
Eigen::VectorXd shape_at(const std::vector<double>& t_s, const std::vector<Eigen::VectorXd>& q, double t) {
  if (t <= t_s.front()) return q.front();
  if (t >= t_s.back()) return q.back();
  const size_t k = static_cast<size_t>(std::upper_bound(t_s.begin(), t_s.end(), t) - t_s.begin());
  const double a = (t - t_s[k - 1]) / (t_s[k] - t_s[k - 1]);
  return (1.0 - a) * q[k - 1] + a * q[k];
}

struct SceneMaker {
  const ancf::CantileverModel& model;
  const tracker::PlanarCalibration& cal;
  const SynthArgs& a;
  double beam_width_m;

  cv::Point2d px(const Eigen::Vector2d& w) const { return cal.world_to_pixel(to_cv(w)); }

  tracker::RenderScene scene(const Eigen::VectorXd& q) const {
    tracker::RenderScene s;
    const double mpp = cal.metres_per_px;
    // The clamp: two blocks around the root, 40 mm back along the clamp direction, 30 mm tall.
    const double ca = model.spec().clamp_angle_rad;
    const Eigen::Vector2d t0(std::cos(ca), std::sin(ca)), n0(-t0.y(), t0.x());
    tracker::RenderPolygon clamp;
    clamp.intensity = 0.18;
    for (const Eigen::Vector2d& c : {Eigen::Vector2d(-0.04, -0.015), Eigen::Vector2d(0.0, -0.015),
                                     Eigen::Vector2d(0.0, 0.015), Eigen::Vector2d(-0.04, 0.015)})
      clamp.points_px.push_back(px(c.x() * t0 + c.y() * n0));
    s.polygons.push_back(clamp);
    // The tip body: a rectangle in the tip frame, centred on its centre of mass.
    const Eigen::Vector4d tip = q.tail<4>();
    const Eigen::Vector2d r = tip.head<2>(), tt = tip.tail<2>().normalized(), nn(-tt.y(), tt.x());
    if (const auto& body = model.spec().tip_body) {
      const Eigen::Vector2d c = r + body->com_offset_m.x() * tt + body->com_offset_m.y() * nn;
      tracker::RenderPolygon box;
      box.intensity = 0.3;
      const double hl = 0.5 * a.tip_length_m, hh = 0.5 * a.tip_height_m;
      for (const auto& [x, y] : {std::pair{-hl, -hh}, std::pair{hl, -hh}, std::pair{hl, hh}, std::pair{-hl, hh}})
        box.points_px.push_back(px(c + x * tt + y * nn));
      s.polygons.push_back(box);
    }
    // The beam: its deformed centreline at its real width.
    tracker::RenderPolyline beam;
    beam.width_px = beam_width_m / mpp;
    beam.intensity = 0.12;
    for (const Eigen::Vector2d& p : model.centreline(q, 8)) beam.points_px.push_back(px(p));
    s.polylines.push_back(beam);
    // The target on the marker point.
    tracker::RenderTarget target;
    target.centre_px = px(model.marker_position<double>(q));
    target.outer_radius_px = 0.5 * a.target_diameter_m / mpp;
    target.inner_radius_px = target.outer_radius_px * (1.0 - a.target_ring);
    s.targets.push_back(target);
    return s;
  }
};

}  // namespace

void run_synth(const SynthArgs& a) {
  const auto start = Clock::now();
  ancf::CantileverExperiment ex = read_experiment(a.experiment);
  const tracker::PlanarCalibration cal = read_planar_calibration(a.calibration);
  auto bad = [](const std::string& what) { throw InputError("flexid synth", what); };
  if (!(a.fps > 0.0)) bad("--fps must be positive");
  if (a.subframes < 1 || a.subframes > 64) bad("--subframes must be 1 to 64");
  if (!(a.target_diameter_m > 0.0 && a.target_ring > 0.0 && a.target_ring < 1.0))
    bad("--target-diameter-m must be positive and --target-ring in (0, 1)");
  const double exposure = a.exposure_s < 0.0 ? 0.5 / a.fps : a.exposure_s;
  if (!(exposure >= 0.0 && exposure <= 1.0 / a.fps)) bad("--exposure-s must be in [0, 1/fps]");
  if (a.duration_s > 0.0) ex.simulation.duration_s = a.duration_s;

  tracker::RenderOptions ro;
  ro.size = {a.width, a.height};
  ro.supersample = a.supersample;
  ro.background_level = a.background;
  ro.read_noise = a.read_noise;
  ro.shot_noise = a.shot_noise;
  ro.flicker_amplitude = a.flicker;
  ro.flicker_hz = a.flicker_hz;
  ro.k1 = a.k1;
  ro.k2 = a.k2;
  ro.bit_depth = a.bit_depth;
  ro.seed = a.seed;
  std::unique_ptr<tracker::FrameRenderer> renderer;
  try {
    renderer = std::make_unique<tracker::FrameRenderer>(ro);
  } catch (const std::invalid_argument& e) {
    bad(e.what());
  }

  // Simulate once; every exposure instant is interpolated between the simulation's steps.
  const ancf::CantileverModel model(ex.beam);
  std::vector<Eigen::VectorXd> shapes;
  ancf::MarkerPath<double> path;
  ancf::IntegratorSummary summary;
  try {
    path = ancf::simulate_marker<double>(model, ex, model.nominal_parameters(), &summary, &shapes);
  } catch (const ancf::SimulationError& e) {
    throw InputError(a.experiment, e.what());
  }
  const auto simulated = Clock::now();
  const double t_end = path.t_s.back();
  const long frames = static_cast<long>(std::floor((t_end - 0.5 * exposure) * a.fps + 1e-9)) + 1;
  if (frames < 1) bad("the simulation is shorter than one frame");

  const double beam_width_m = ex.beam.section.shape == ancf::CrossSection::Shape::kCircle
                                  ? ex.beam.section.diameter_m
                                  : ex.beam.section.thickness_m;
  const SceneMaker maker{model, cal, a, beam_width_m};
  std::unique_ptr<tracker::FootageWriter> writer;
  try {
    writer = std::make_unique<tracker::FootageWriter>(a.output, a.fps, ro.size, a.bit_depth);
  } catch (const std::exception& e) {
    throw InputError(a.output, e.what());
  }
  std::unique_ptr<AtomicFile> truth;
  if (!a.truth.empty()) {
    truth = std::make_unique<AtomicFile>(a.truth);
    truth->stream() << "frame,t_s,u_px,v_px,x_m,y_m\n";
  }
  std::vector<tracker::RenderScene> exposure_scenes(static_cast<size_t>(a.subframes));
  char line[200];
  for (long k = 0; k < frames; ++k) {
    const double t = static_cast<double>(k) / a.fps;
    cv::Point2d uv(0, 0), xy(0, 0);
    for (int m = 0; m < a.subframes; ++m) {
      // The exposure is centred on the frame's time stamp; before the release the beam is held.
      const double tm = std::max(0.0, t + exposure * ((m + 0.5) / a.subframes - 0.5));
      const Eigen::VectorXd q = shape_at(path.t_s, shapes, tm);
      exposure_scenes[static_cast<size_t>(m)] = maker.scene(q);
      const Eigen::Vector2d w = model.marker_position<double>(q);
      xy += to_cv(w);
      uv += renderer->distort(cal.world_to_pixel(to_cv(w)));
    }
    uv /= a.subframes;
    xy /= a.subframes;
    writer->write(renderer->render(exposure_scenes, k, t));
    if (truth) {
      std::snprintf(line, sizeof line, "%ld,%.9f,%.6f,%.6f,%.9e,%.9e\n", k, t, uv.x, uv.y, xy.x, xy.y);
      truth->stream() << line;
    }
  }
  try {
    writer->commit();
  } catch (const std::exception& e) {
    throw InputError(a.output, e.what());
  }
  if (truth) truth->commit();
  const auto done = Clock::now();
  if (!a.quiet) {
    const double sim_s = std::chrono::duration<double>(simulated - start).count();
    const double ren_s = std::chrono::duration<double>(done - simulated).count();
    std::ostringstream msg;
    msg << "flexid synth: " << frames << " frames " << a.width << "x" << a.height << " at " << a.fps << " fps, "
        << writer->format() << " -> " << a.output << "; simulation " << summary.brief_report() << " in "
        << std::round(sim_s * 10) / 10 << " s, rendering " << std::round(ren_s * 10) / 10 << " s ("
        << std::round(frames / std::max(ren_s, 1e-9)) << " frames/s)";
    if (a.k1 != 0.0 || a.k2 != 0.0) {
      const cv::Matx33d K = renderer->camera_matrix();
      msg << "; lens: camera_matrix [[" << K(0, 0) << ",0," << K(0, 2) << "],[0," << K(1, 1) << "," << K(1, 2)
          << "],[0,0,1]] dist_coeffs [" << a.k1 << "," << a.k2 << ",0,0,0]";
    }
    std::cerr << msg.str() << std::endl;
  }
}

Verb add_synth(CLI::App& app) {
  auto a = std::make_shared<SynthArgs>();
  CLI::App* cmd = app.add_subcommand("synth", "Render synthetic high-speed footage of a simulated experiment");
  cmd->add_option("experiment", a->experiment, "experiment.yaml")->required();
  cmd->add_option("--calibration", a->calibration, "calibration.yaml (planar: origin_px, metres_per_px, x_axis_deg)")
      ->required();
  cmd->add_option("-o,--output", a->output,
                  "VIDEO: .avi (Motion JPEG), .mkv (FFV1), .mp4 (H.264) or a folder path ending in '/' (PNG)")
      ->required();
  cmd->add_option("--truth", a->truth, "TRUTH.csv: frame,t_s,u_px,v_px,x_m,y_m (exposure-averaged target centre)");
  cmd->add_option("--fps", a->fps, "frame rate [1/s]")->capture_default_str();
  cmd->add_option("--width", a->width, "frame width [px]")->capture_default_str();
  cmd->add_option("--height", a->height, "frame height [px]")->capture_default_str();
  cmd->add_option("--exposure-s", a->exposure_s, "exposure time [s] (default: half the frame interval)");
  cmd->add_option("--subframes", a->subframes, "instants averaged over the exposure")->capture_default_str();
  cmd->add_option("--supersample", a->supersample, "samples per pixel each way")->capture_default_str();
  cmd->add_option("--duration-s", a->duration_s, "footage length [s] (default: the experiment's duration)");
  cmd->add_option("--background", a->background, "background brightness [0..1]")->capture_default_str();
  cmd->add_option("--read-noise", a->read_noise, "sensor read noise, sigma in full-scale units")
      ->capture_default_str();
  cmd->add_option("--shot-noise", a->shot_noise, "shot noise: sigma^2 += shot^2 * intensity")->capture_default_str();
  cmd->add_option("--flicker", a->flicker, "illumination flicker amplitude [0..1)")->capture_default_str();
  cmd->add_option("--flicker-hz", a->flicker_hz, "flicker frequency [Hz]")->capture_default_str();
  cmd->add_option("--k1", a->k1, "radial lens distortion k1 (OpenCV model, f = image width)")->capture_default_str();
  cmd->add_option("--k2", a->k2, "radial lens distortion k2")->capture_default_str();
  cmd->add_option("--bit-depth", a->bit_depth, "8 or 16 (16: PNG folder only)")->capture_default_str();
  cmd->add_option("--seed", a->seed, "noise seed")->capture_default_str();
  cmd->add_option("--target-diameter-m", a->target_diameter_m, "target outer diameter [m]")->capture_default_str();
  cmd->add_option("--target-ring", a->target_ring, "dark ring width / outer radius")->capture_default_str();
  cmd->add_option("--tip-length-m", a->tip_length_m, "tip body drawn: length along the tip tangent [m]")
      ->capture_default_str();
  cmd->add_option("--tip-height-m", a->tip_height_m, "tip body drawn: height along the tip normal [m]")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", a->quiet, "no summary line on stderr");
  return {cmd, [a] { run_synth(*a); }};
}

}  // namespace flexid::app
