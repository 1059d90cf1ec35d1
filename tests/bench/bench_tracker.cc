// Throughput of the tracker on 8-bit footage (640 x 480 unless the name gives a size):
//  - BM_TrackOnly: tracking alone on frames already decoded (one thread), frames/s;
//  - BM_DecodeOnly/<codec>: cv::VideoCapture (FFmpeg) reading the file, nothing else: the baseline;
//  - BM_FlexidTrack/<codec>: the whole `flexid track` (run_track: open, decode, grey, detect, track,
//    write TRACK.csv) on the same file with the same OpenCV.
// Decoding and `flexid track` report wall time (items_per_second from it) and the CPU time of the
// whole process (all threads: `flexid track` decodes on a second thread while it tracks).
//  - BM_DecodeBoth/MJPG: two such videos read frame by frame in one loop (the stereo baseline);
//  - BM_FlexidTrackStereo/MJPG: the whole `flexid track LEFT RIGHT --calibration STEREO.yaml` on them.
//  - BM_DecodeReader/<codec>/<size>: flexid's own footage reader (open_footage, colour frames as
//    `flexid track` asks for them), nothing else: the yardstick for BM_FlexidTrack/<codec>/<size>;
//  - BM_PrefetchReader/MJPG/512x160: the same reader behind prefetch() (decoded on a second thread,
//    taken on this one, nothing else): what the hand-over between the threads costs;
//  - BM_RepeatedFrames: the repeated-frame check on 640 x 560 colour frames not in the cache.
// The videos (1500 frames of a disk-and-ring target on a damped path, noise sigma 2) are written once
// to the temporary folder.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <sys/resource.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "../tracker/test_scene.h"
#include "flexid/tracker/footage.h"
#include "flexid/tracker/repeated_frames.h"
#include "flexid/tracker/target.h"
#include "flexid/tracker/tracker.h"
#include "verb_track.h"

namespace {

using namespace flexid::tracker;

constexpr int kW = 640, kH = 480, kFrames = 1500;

// Frame i of a w x h clip: the target swings over about half the width and a sixth of the height.
cv::Mat render_frame(int i, cv::RNG& rng, int w = kW, int h = kH) {
  test::DampedPath path;
  path.centre = {w / 2.0, h / 2.0};
  path.amplitude_u = 0.23 * w, path.amplitude_v = 0.083 * h, path.period_frames = 120;
  test::Scene s(w, h, 120.0);
  s.disk_ring(path.at(i), {}, 4);
  return test::expose(s.image(), {}, 2.0, rng);
}

const std::vector<cv::Mat>& frames() {
  static std::vector<cv::Mat> f = [] {
    std::vector<cv::Mat> v;
    cv::RNG rng(1);
    for (int i = 0; i < kFrames; ++i) v.push_back(render_frame(i, rng));
    return v;
  }();
  return f;
}

// A clip of w x h and `n` frames written once to the temporary folder (640 x 480: the frames above).
std::string video(const std::string& ext, int fourcc, int w = kW, int h = kH, int n = kFrames) {
  const std::string size = w == kW && h == kH ? "" : "_" + std::to_string(w) + "x" + std::to_string(h) + "_" + std::to_string(n);
  const std::string path = (std::filesystem::temp_directory_path() / ("flexid_bench_tracker" + size + ext)).string();
  if (!std::filesystem::exists(path)) {
    cv::VideoWriter out(path, cv::CAP_FFMPEG, fourcc, 500.0, cv::Size(w, h), false);
    cv::RNG rng(1);
    for (int i = 0; i < n; ++i) out.write(w == kW && h == kH ? frames()[static_cast<size_t>(i)] : render_frame(i, rng, w, h));
  }
  return path;
}

// flexid's footage reader alone (the frames `flexid track` gets, decoded on this thread).
void decode_reader(benchmark::State& state, const std::string& path) {
  long n = 0;
  FootageOptions o;
  o.keep_colour = true;
  for (auto _ : state) {
    const auto reader = open_footage(path, o);
    cv::Mat m;
    while (reader->read(m)) ++n;
  }
  state.SetItemsProcessed(n);
}

// The first 300 frames above as the BGR colour frames a video reader hands the tracker (280 MB:
// still far beyond the caches).
const std::vector<cv::Mat>& colour_frames() {
  static std::vector<cv::Mat> f = [] {
    std::vector<cv::Mat> v;
    for (size_t i = 0; i < 300; ++i) {
      cv::Mat c;
      cv::cvtColor(frames()[i], c, cv::COLOR_GRAY2BGR);
      v.push_back(c);
    }
    return v;
  }();
  return f;
}

// The tracker alone on frames in memory (grey, argument 0; colour, 1: the grey levels of the
// pixels it looks at converted on the way).
void BM_TrackOnly(benchmark::State& state) {
  const auto& f = state.range(0) == 1 ? colour_frames() : frames();
  const auto d = detect_targets(f[0], {});
  if (d.empty()) {
    state.SkipWithError("no target");
    return;
  }
  TargetTracker t(d[0]);
  size_t i = 0, lost = 0;
  for (auto _ : state) {
    const TrackPoint p = t.track(f[i]);
    lost += !p.found;
    benchmark::DoNotOptimize(p);
    if (++i == f.size()) i = 0, t = TargetTracker(d[0]);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["lost"] = static_cast<double>(lost);
}
BENCHMARK(BM_TrackOnly)->Arg(0)->Arg(1)->MinTime(2.0);

// The first frame's detection (once per file: `flexid track` cannot track before it).
void BM_DetectFirstFrame(benchmark::State& state) {
  cv::RNG rng(1);
  const cv::Mat f = render_frame(0, rng, static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  for (auto _ : state) benchmark::DoNotOptimize(detect_targets(f, {}));
}
BENCHMARK(BM_DetectFirstFrame)->Args({512, 160})->Args({640, 560})->Args({1024, 1024})->Unit(benchmark::kMillisecond);

void decode_only(benchmark::State& state, const std::string& path) {
  long n = 0;
  for (auto _ : state) {
    cv::VideoCapture cap(path, cv::CAP_FFMPEG);
    cv::Mat m;
    while (cap.read(m)) ++n;
  }
  state.SetItemsProcessed(n);
}

// CPU time of the calling thread [s].
double thread_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// The whole `flexid track` with arguments a (quiet), `frames` frames per iteration; the counter
// tracking_thread_us: this thread's CPU per frame (tracking, the repeated-frame check, waiting for
// frames; decoding is on other threads).
void run_track_verb(benchmark::State& state, flexid::app::TrackArgs a, int frames = kFrames) {
  a.progress = false;
  a.quiet = true;
  long n = 0;
  double cpu = 0.0;
  for (auto _ : state) {
    const double c0 = thread_cpu_s();
    flexid::app::run_track(a);
    cpu += thread_cpu_s() - c0;
    n += frames;
  }
  state.SetItemsProcessed(n);
  state.counters["tracking_thread_us"] = 1e6 * cpu / static_cast<double>(n);
}

void flexid_track(benchmark::State& state, const std::string& path, int frames = kFrames) {
  flexid::app::TrackArgs a;
  a.video = path;
  a.output = (std::filesystem::temp_directory_path() / "flexid_bench_track.csv").string();
  run_track_verb(state, a, frames);
}

// Two copies of a video (the same frames under two names) and a pair of cameras 0.2 m apart, 1 m
// from the origin, converging on it: the same pixel in both views is a point near the origin.
std::pair<std::string, std::string> stereo_videos(const std::string& ext, int fourcc) {
  const std::string a = video(ext, fourcc);
  const std::string b = (std::filesystem::temp_directory_path() / ("flexid_bench_tracker_right" + ext)).string();
  if (!std::filesystem::exists(b)) std::filesystem::copy_file(a, b);
  return {a, b};
}

std::string stereo_yaml() {
  const std::string path = (std::filesystem::temp_directory_path() / "flexid_bench_stereo.yaml").string();
  const double c = std::cos(0.2), s = std::sin(0.2);  // each camera turned 0.2 rad towards the other
  std::ofstream(path) << "cameras:\n"
                      << "  - {image_size_px: [640, 480], camera_matrix: [[800, 0, 320], [0, 800, 240], [0, 0, 1]], dist_coeffs: [], "
                      << "rotation: [[" << c << ", 0, " << s << "], [0, -1, 0], [" << s << ", 0, " << -c << "]], translation_m: [0, 0, 1.0198]}\n"
                      << "  - {image_size_px: [640, 480], camera_matrix: [[800, 0, 320], [0, 800, 240], [0, 0, 1]], dist_coeffs: [], "
                      << "rotation: [[" << c << ", 0, " << -s << "], [0, -1, 0], [" << -s << ", 0, " << -c << "]], translation_m: [0, 0, 1.0198]}\n";
  return path;
}

void decode_both(benchmark::State& state, const std::pair<std::string, std::string>& paths) {
  long n = 0;
  for (auto _ : state) {
    cv::VideoCapture a(paths.first, cv::CAP_FFMPEG), b(paths.second, cv::CAP_FFMPEG);
    cv::Mat ma, mb;
    while (a.read(ma) && b.read(mb)) ++n;
  }
  state.SetItemsProcessed(n);
}

void flexid_track_stereo(benchmark::State& state, const std::pair<std::string, std::string>& paths) {
  flexid::app::TrackArgs a;
  a.video = paths.first;
  a.video2 = paths.second;
  a.calibration = stereo_yaml();
  a.output = (std::filesystem::temp_directory_path() / "flexid_bench_track_stereo.csv").string();
  run_track_verb(state, a);
}

void BM_DecodeOnly_MJPG(benchmark::State& s) { decode_only(s, video(".avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G'))); }
void BM_FlexidTrack_MJPG(benchmark::State& s) { flexid_track(s, video(".avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G'))); }
void BM_DecodeOnly_FFV1(benchmark::State& s) { decode_only(s, video(".mkv", cv::VideoWriter::fourcc('F', 'F', 'V', '1'))); }
void BM_FlexidTrack_FFV1(benchmark::State& s) { flexid_track(s, video(".mkv", cv::VideoWriter::fourcc('F', 'F', 'V', '1'))); }
void BM_DecodeOnly_H264(benchmark::State& s) { decode_only(s, video(".mp4", cv::VideoWriter::fourcc('a', 'v', 'c', '1'))); }
void BM_FlexidTrack_H264(benchmark::State& s) { flexid_track(s, video(".mp4", cv::VideoWriter::fourcc('a', 'v', 'c', '1'))); }
void BM_DecodeBoth_MJPG(benchmark::State& s) { decode_both(s, stereo_videos(".avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G'))); }
void BM_FlexidTrackStereo_MJPG(benchmark::State& s) { flexid_track_stereo(s, stereo_videos(".avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G'))); }
const int kMJPG = cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), kH264 = cv::VideoWriter::fourcc('a', 'v', 'c', '1');
void BM_DecodeReader_H264_640x560(benchmark::State& s) { decode_reader(s, video(".mp4", kH264, 640, 560)); }
void BM_FlexidTrack_H264_640x560(benchmark::State& s) { flexid_track(s, video(".mp4", kH264, 640, 560)); }
void BM_DecodeReader_MJPG_512x160(benchmark::State& s) { decode_reader(s, video(".avi", kMJPG, 512, 160)); }
void BM_FlexidTrack_MJPG_512x160(benchmark::State& s) { flexid_track(s, video(".avi", kMJPG, 512, 160)); }
void BM_PrefetchReader_MJPG_512x160(benchmark::State& state) {
  const std::string path = video(".avi", kMJPG, 512, 160);
  long n = 0;
  FootageOptions o;
  o.keep_colour = true;
  for (auto _ : state) {
    const auto reader = prefetch(open_footage(path, o), 16);
    cv::Mat m;
    while (reader->read(m)) ++n;
  }
  state.SetItemsProcessed(n);
}
void BM_RepeatedFrames(benchmark::State& state) {
  std::vector<cv::Mat> f(48);  // 48 MB: beyond the caches, as frames fresh from a decoder
  cv::RNG rng(3);
  for (cv::Mat& m : f) {
    m.create(560, 640, CV_8UC3);
    rng.fill(m, cv::RNG::NORMAL, 128, 2);
  }
  RepeatedFrames r;
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(r.next(f[i++ % f.size()]));
}
void BM_DecodeReader_MJPG_512x160_6000(benchmark::State& s) { decode_reader(s, video(".avi", kMJPG, 512, 160, 6000)); }
void BM_FlexidTrack_MJPG_512x160_6000(benchmark::State& s) { flexid_track(s, video(".avi", kMJPG, 512, 160, 6000), 6000); }
BENCHMARK(BM_DecodeReader_H264_640x560)->Unit(benchmark::kMillisecond)->MinTime(3.0)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_FlexidTrack_H264_640x560)->Unit(benchmark::kMillisecond)->MinTime(3.0)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_DecodeReader_MJPG_512x160)->Unit(benchmark::kMillisecond)->MinTime(3.0)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_FlexidTrack_MJPG_512x160)->Unit(benchmark::kMillisecond)->MinTime(3.0)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_PrefetchReader_MJPG_512x160)->Unit(benchmark::kMillisecond)->MinTime(3.0)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_RepeatedFrames);
BENCHMARK(BM_DecodeReader_MJPG_512x160_6000)->Unit(benchmark::kMillisecond)->MinTime(3.0)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_FlexidTrack_MJPG_512x160_6000)->Unit(benchmark::kMillisecond)->MinTime(3.0)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_DecodeBoth_MJPG)->Unit(benchmark::kMillisecond)->MinTime(3.0)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_FlexidTrackStereo_MJPG)->Unit(benchmark::kMillisecond)->MinTime(3.0)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_DecodeOnly_MJPG)->Unit(benchmark::kMillisecond)->MinTime(3.0)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_FlexidTrack_MJPG)->Unit(benchmark::kMillisecond)->MinTime(3.0)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_DecodeOnly_FFV1)->Unit(benchmark::kMillisecond)->Iterations(1)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_FlexidTrack_FFV1)->Unit(benchmark::kMillisecond)->Iterations(1)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_DecodeOnly_H264)->Unit(benchmark::kMillisecond)->MinTime(3.0)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_FlexidTrack_H264)->Unit(benchmark::kMillisecond)->MinTime(3.0)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
