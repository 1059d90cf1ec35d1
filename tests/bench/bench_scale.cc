// How `flexid track` scales with a recording's length and frame size, as a whole process:
//   BM_TrackScale/<width>/<height>/<frames>: the installed-layout `flexid track` binary run on an
//   H.264 clip of that size and length (written once to the temporary folder by this program), in a
//   child process; counters: the child's peak resident set (peak_rss_MB: its VmHWM, read from
//   /proc every 10 ms until it exits; wait4's ru_maxrss would also count this program's own memory,
//   which Linux charges to a spawned child at its exec), its CPU time, and frames per second of wall time.
// The clip: a disk-and-ring target (outer radius 10 px) on a damped elliptical path over a lit,
// vignetted background with a slow flicker, 8-bit grey, 500 fps; no sensor noise, so that a 20 000
// frame 1024 x 1024 clip stays small on disk (the decoder's work per pixel is the codec's either way).
// Run by hand (Release): build/release/tests/bench/bench_scale
#include <benchmark/benchmark.h>

#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

extern char** environ;

namespace {

// The lit background once per size: gain 120 with a 20 % vignette.
cv::Mat1f background(int w, int h) {
  cv::Mat1f b(h, w);
  const double um = 0.5 * (w - 1), vm = 0.5 * (h - 1), rr = um * um + vm * vm;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) b(y, x) = static_cast<float>(120.0 * (1.0 - 0.2 * ((x - um) * (x - um) + (y - vm) * (y - vm)) / rr));
  return b;
}

// The target drawn 4 x 4 supersampled into `img` at centre (u, v), levels 220 (disk) and 40 (ring).
void draw_target(cv::Mat1f& img, double u, double v) {
  const double r1 = 6.0, r2 = 10.0;
  for (int y = static_cast<int>(v - r2 - 1); y <= static_cast<int>(v + r2 + 1); ++y)
    for (int x = static_cast<int>(u - r2 - 1); x <= static_cast<int>(u + r2 + 1); ++x) {
      if (x < 0 || y < 0 || x >= img.cols || y >= img.rows) continue;
      double sum = 0;
      int in = 0;
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
          const double d = std::hypot(x + (i + 0.5) / 4 - 0.5 - u, y + (j + 0.5) / 4 - 0.5 - v);
          if (d < r2) sum += d < r1 ? 220.0 : 40.0, ++in;
        }
      img(y, x) = static_cast<float>((sum + (16 - in) * img(y, x)) / 16);
    }
}

std::string clip(int w, int h, int frames) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("flexid_bench_scale_" + std::to_string(w) + "x" + std::to_string(h) + "_" +
                             std::to_string(frames) + ".mp4"))
                               .string();
  if (std::filesystem::exists(path)) return path;
  const std::string part = path + ".part.mp4";
  cv::VideoWriter out(part, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), 500.0, cv::Size(w, h), false);
  if (!out.isOpened()) throw std::runtime_error("cannot write " + part);
  const cv::Mat1f bg = background(w, h);
  cv::Mat1f f;
  cv::Mat frame;
  for (int k = 0; k < frames; ++k) {
    const double e = std::exp(-k / 20000.0), a = 2 * M_PI * k / 120.0;
    bg.copyTo(f);
    draw_target(f, 0.5 * w + 0.3 * w * e * std::cos(a), 0.5 * h + 0.1 * h * e * std::sin(a + 0.3));
    f.convertTo(frame, CV_8U, 1.0 + 0.01 * std::sin(2 * M_PI * k / 700.0));
    out.write(frame);
  }
  out.release();
  std::filesystem::rename(part, path);
  return path;
}

struct ChildRun {
  double wall_s = 0, cpu_s = 0, peak_rss_mb = 0;
};

// The VmHWM line of /proc/<pid>/status [MB]; 0 when it cannot be read.
double peak_rss_mb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // kB
  return 0.0;
}

// argv run as a child process: its wall and CPU time (wait4) and peak RSS (VmHWM, polled).
ChildRun run_child(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) throw std::runtime_error("cannot start " + args[0]);
  int status = 0;
  rusage ru{};
  ChildRun r;
  pid_t done = 0;
  while ((done = wait4(pid, &status, WNOHANG, &ru)) == 0) {
    r.peak_rss_mb = std::max(r.peak_rss_mb, peak_rss_mb(pid));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (done != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error(args[0] + " failed");
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu_s = ru.ru_utime.tv_sec + ru.ru_stime.tv_sec + 1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  return r;
}

void BM_TrackScale(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1)), n = static_cast<int>(state.range(2));
  std::string video;
  try {
    video = clip(w, h, n);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const std::string out = (std::filesystem::temp_directory_path() / "flexid_bench_scale_track.csv").string();
  ChildRun r;
  for (auto _ : state) {
    try {
      r = run_child({FLEXID_BINARY, "track", video, "-o", out, "--no-progress"});
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      return;
    }
    state.SetIterationTime(r.wall_s);
  }
  state.counters["peak_rss_MB"] = r.peak_rss_mb;
  state.counters["cpu_s"] = r.cpu_s;
  state.counters["frames_per_s"] = n / r.wall_s;
  state.counters["cpu_us_per_frame"] = 1e6 * r.cpu_s / n;
}
// Length at 1024 x 1024, then size at 20 000 frames.
BENCHMARK(BM_TrackScale)
    ->Args({1024, 1024, 5000})
    ->Args({1024, 1024, 10000})
    ->Args({1024, 1024, 20000})
    ->Args({256, 256, 20000})
    ->Args({512, 512, 20000})
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
