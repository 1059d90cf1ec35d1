// flexid demo: the README's first command. Runs the whole workflow on a bundled synthetic
// clip in videos/ and compares what it found with the parameters the clip was rendered with.
#include "verb_demo.h"

#include "verb_fit.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "experiment_yaml.h"
#include "input_error.h"
#include "report/verb_report.h"
#include "track_csv.h"
#include "verb_run.h"
#include "verbs.h"

#ifndef FLEXID_SOURCE_DIR
#define FLEXID_SOURCE_DIR ""
#endif

namespace flexid::app {

namespace fs = std::filesystem;

std::string find_videos_dir() {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("FLEXID_VIDEOS"); env && *env) candidates.emplace_back(env);
  if (*FLEXID_SOURCE_DIR) candidates.push_back(fs::path(FLEXID_SOURCE_DIR) / "videos");
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path().parent_path() / "share" / "flexid" / "videos");
    candidates.push_back(exe.parent_path().parent_path().parent_path() / "videos");  // build/<preset>/apps/flexid
  }
  for (const fs::path& c : candidates)
    if (fs::is_directory(c / "large_release") && fs::is_directory(c / "plate")) return c.string();
  return "";
}

namespace {

// The stereo plate sample's target, as videos/make_videos.sh renders it (synth's --target-diameter-m).
constexpr double kStereoSampleTargetDiameterM = 0.020;

// The sample's clip `stem`.avi (.mkv, .mp4); an InputError naming the folder when it is not there.
fs::path sample_clip(const fs::path& s, const std::string& stem) {
  for (const char* ext : {".avi", ".mkv", ".mp4"})
    if (fs::exists(s / (stem + ext))) return s / (stem + ext);
  throw InputError(s.string(), "holds no " + stem + ".avi");
}

}  // namespace

void run_demo(const DemoArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  if (a.stereo && !a.plate)
    throw InputError("--stereo", "the bundled stereo sample is the plate's: flexid demo --plate --stereo");
  const std::string videos = find_videos_dir();
  if (videos.empty())
    throw InputError("flexid demo", "cannot find the bundled videos/ folder (set FLEXID_VIDEOS to it)");
  const std::string sample = a.stereo ? "plate_stereo" : a.plate ? "plate" : a.sample;
  const fs::path s = fs::path(videos) / sample;
  const fs::path video = sample_clip(s, a.stereo ? "left" : sample);
  RunArgs r;
  if (a.stereo) {
    r.video2 = sample_clip(s, "right").string();
    r.target_diameter_m = kStereoSampleTargetDiameterM;
  }
  r.video = video.string();
  r.experiment = (s / "experiment.yaml").string();
  r.calibration = (s / "calibration.yaml").string();
  r.out = a.out;
  r.uncertainty = a.uncertainty;
  r.title = "flexid demo: " + sample + " (synthetic footage, true parameters known)";
  r.truth = read_truth((s / "truth.yaml").string());
  r.truth_source = (s / "truth.yaml").string() + " (the parameters the footage was rendered with)";
  const RunResult res = run_pipeline(r);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  auto load = [](const fs::path& p) {
    std::ifstream in(p);
    nlohmann::json j;
    if (in) try {
        j = nlohmann::json::parse(in);
      } catch (const std::exception&) {
      }
    return j;
  };
  const nlohmann::json fit = load(fs::path(a.out) / "fit.json"), id = load(fs::path(a.out) / "identify.json");
  auto value = [](const nlohmann::json& j, const char* k) {
    return j.is_object() && j.contains(k) && j[k].is_number() ? j[k].get<double>() : NAN;
  };
  char line[256];
  std::cout << "flexid demo: " << video.filename().string() << (a.stereo ? " + " + fs::path(r.video2).filename().string() : "")
            << "\n  sample:   "
            << read_experiment_file((s / "truth.yaml").string()).description << "\n";
  if (fs::exists(fs::path(a.out) / "track.csv")) {
    try {
      const TrackTable t = read_track_csv((fs::path(a.out) / "track.csv").string());
      long found = 0;
      for (size_t i = 0; i < t.rows(); ++i) found += t.column("quality")[i] > 0 && std::isfinite(t.column("u_px")[i]);
      std::snprintf(line, sizeof line, "  track:    %zu frames, %ld found, %ld lost\n", t.rows(), found,
                    static_cast<long>(t.rows()) - found);
      std::cout << line;
    } catch (const std::exception&) {
    }
  }
  const double E_true = r.truth["youngs_modulus_pa"], a_true = r.truth["alpha_per_s"];
  auto compare = [&](const char* what, double found, double truth, double scale, const char* unit, const char* how) {
    if (std::isfinite(found)) {
      std::snprintf(line, sizeof line, "  %-8s  %.5g %s found (%s), true %.5g %s: %+.2f %%\n", what, found * scale, unit,
                    how, truth * scale, unit, 100.0 * (found / truth - 1.0));
    } else {
      std::snprintf(line, sizeof line, "  %-8s  not found, true %.5g %s\n", what, truth * scale, unit);
    }
    std::cout << line;
  };
  compare("E", value(fit, "youngs_modulus_pa"), E_true, 1e-9, "GPa", "fit");
  compare("alpha", value(fit, "alpha_per_s"), a_true, 1.0, "1/s", "fit");
  if (std::isfinite(value(id, "youngs_modulus_pa"))) compare("E", value(id, "youngs_modulus_pa"), E_true, 1e-9, "GPa", "identify");
  if (!res.ok) std::cout << "  FAILED:   the " << res.failed_stage << " stage: " << res.error << "\n";
  for (const std::string& u : res.untrusted) std::cout << "  UNTRUSTED: " << u << "\n";
  std::snprintf(line, sizeof line, "  wall time %.1f s\n", wall);
  std::cout << line;
  std::cout << "  report:   " << fs::absolute(res.report.html).string() << std::endl;
  if (!res.ok) throw InputError(video.string(), "the " + res.failed_stage + " stage failed: " + res.error);
  if (!res.untrusted.empty()) throw UntrustedResult(untrusted_summary(res));
}

Verb add_demo(CLI::App& app) {
  auto a = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand("demo", "Run the whole workflow on a bundled sample (the large release; --plate: the plate; --plate --stereo: the plate from two cameras)");
  cmd->add_option("--out", a->out, "DIR for the run's files and report")->capture_default_str();
  cmd->add_option("--sample", a->sample, "the sample in videos/ (large_release, small_release, impact, plate)")
      ->capture_default_str();
  cmd->add_flag("--plate", a->plate, "the bundled plate sample (videos/plate: the paper's plate, one perspective camera)");
  cmd->add_flag("--stereo", a->stereo,
                "with --plate: the stereo plate sample (videos/plate_stereo: the same plate filmed by two cameras, "
                "tracked in 3D)");
  add_uncertainty_option(cmd, &a->uncertainty);
  return {cmd, [a] { run_demo(*a); }};
}

}  // namespace flexid::app
