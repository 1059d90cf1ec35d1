// Every input format read frame-exact: the frame count and a known frame's pixels, against frames
// written here (and the real Photron recording in tests/data/photron-sample).
#include "flexid/tracker/footage.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "flexid/tracker/photron.h"

namespace fs = std::filesystem;

namespace flexid::tracker {
namespace {

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() / ("flexid-footage-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// Frame i of a test sequence: a smooth gradient plus a bright block whose position encodes i, so
/// that a dropped or repeated frame is seen even through a lossy codec. `maxv` 255 or 65535.
cv::Mat frame_of(int i, int w, int h, int type) {
  cv::Mat1f f(h, w);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) f(y, x) = static_cast<float>(40 + 0.5 * x + 0.3 * y + 0.37 * i);
  const int bx = 4 + (i * 7) % (w - 20), by = 4 + (i * 3) % (h - 20);
  f(cv::Rect(bx, by, 12, 12)).setTo(220);
  cv::Mat out;
  f.convertTo(out, type, type == CV_16U ? 257.0 : 1.0, type == CV_16U ? 7.0 : 0.0);  // 16 bit: low byte used too
  return out;
}

double mean_abs_diff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  return cv::mean(d)[0];
}

/// Reads all frames; checks the count, and that every frame is nearest to its own source frame
/// (no drop, no repeat), within `tolerance` mean absolute grey levels (0: bit-exact).
void expect_frame_exact(const std::string& path, int n, int w, int h, int type, double tolerance, double fps = 0) {
  FootageOptions opt;
  opt.fps_override = fps;
  auto r = open_footage(path, opt);
  EXPECT_EQ(r->info().width, w);
  EXPECT_EQ(r->info().height, h);
  cv::Mat f;
  int i = 0;
  while (r->read(f)) {
    ASSERT_LT(i, n);
    ASSERT_EQ(f.type(), type) << path;
    const double own = mean_abs_diff(f, frame_of(i, w, h, type));
    if (tolerance == 0) {
      ASSERT_EQ(own, 0.0) << path << " frame " << i;
    } else {
      ASSERT_LE(own, tolerance) << path << " frame " << i;
      for (int j : {i - 1, i + 1})
        if (j >= 0 && j < n) {
          ASSERT_LT(own, mean_abs_diff(f, frame_of(j, w, h, type))) << path << " frame " << i;
        }
    }
    ++i;
  }
  EXPECT_EQ(i, n) << path;
}

void write_video(const std::string& path, int fourcc, int n, double fps) {
  cv::VideoWriter wr(path, cv::CAP_FFMPEG, fourcc, fps, cv::Size(96, 64), false);
  ASSERT_TRUE(wr.isOpened()) << path;
  for (int i = 0; i < n; ++i) wr.write(frame_of(i, 96, 64, CV_8U));
}

// Lossy codecs: MJPG and H.264 at their default quality change a smooth frame by about one grey
// level on average; 3 allows for that and still tells neighbouring frames apart (they differ by the
// moved 12 x 12 block: about 6 grey levels on average).
TEST(Footage, AviMjpg) {
  TempDir d;
  write_video(d / "a.avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 40, 500.0);
  expect_frame_exact(d / "a.avi", 40, 96, 64, CV_8U, 3.0);
  EXPECT_DOUBLE_EQ(open_footage(d / "a.avi")->info().fps, 500.0);
}

// An FFV1 (lossless) .mkv of n frames in d, opened for colour frames.
std::unique_ptr<FootageReader> open_colour_ffv1(const TempDir& d, int n) {
  write_video(d / "a.mkv", cv::VideoWriter::fourcc('F', 'F', 'V', '1'), n, 250.0);
  FootageOptions o;
  o.keep_colour = true;
  return open_footage(d / "a.mkv", o);
}

// How far the grey of a decoded colour frame is from frame i's original.
double grey_error(const cv::Mat& bgr, int i) {
  cv::Mat g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  return mean_abs_diff(g, frame_of(i, 96, 64, CV_8U));
}

TEST(Footage, KeepColourDeliversTheDecodedBgrFrames) {
  TempDir d;
  auto r = open_colour_ffv1(d, 3);
  cv::Mat f;
  ASSERT_TRUE(r->read(f));
  EXPECT_EQ(f.type(), CV_8UC3);
  EXPECT_EQ(grey_error(f, 0), 0.0);
}

/// Colour frames are buffers of their own: a frame the caller keeps is never written again, and a
/// frame only the caller holds (the one the next frame replaces) is decoded into in place, keeping
/// its pages. FFV1 is lossless: every frame equals its original exactly.
TEST(Footage, ColourFramesAreOwnBuffersDecodedInPlaceWhenNobodyKeepsThem) {
  TempDir d;
  auto r = open_colour_ffv1(d, 6);
  cv::Mat f;
  ASSERT_TRUE(r->read(f));
  const cv::Mat kept = f;  // held: frame 1 must go into a buffer of its own
  ASSERT_TRUE(r->read(f));
  EXPECT_NE(f.data, kept.data);
  const uchar* in_place = f.data;
  for (int i = 2; i < 6; ++i) {
    ASSERT_TRUE(r->read(f));
    EXPECT_EQ(f.data, in_place) << "frame " << i << ": only the caller held the buffer";
    EXPECT_EQ(grey_error(f, i), 0.0) << "frame " << i;
  }
  EXPECT_EQ(grey_error(kept, 0), 0.0);
}

TEST(Footage, Mp4H264) {
  TempDir d;
  write_video(d / "a.mp4", cv::VideoWriter::fourcc('a', 'v', 'c', '1'), 40, 1000.0);
  expect_frame_exact(d / "a.mp4", 40, 96, 64, CV_8U, 3.0);
}

TEST(Footage, MkvFfv1IsLossless) {
  TempDir d;
  write_video(d / "a.mkv", cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 40, 250.0);
  expect_frame_exact(d / "a.mkv", 40, 96, 64, CV_8U, 0.0);
}

TEST(Footage, FpsOverrideReplacesTheContainersRate) {
  TempDir d;
  write_video(d / "a.mkv", cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 5, 30.0);
  FootageOptions o;
  o.fps_override = 2000.0;
  auto r = open_footage(d / "a.mkv", o);
  EXPECT_DOUBLE_EQ(r->info().fps, 2000.0);
  EXPECT_EQ(r->info().fps_source, "--fps");
  EXPECT_EQ(r->info().notes.size(), 1u);
}

void write_folder(const TempDir& d, const std::string& ext, int type, int n) {
  fs::create_directories(d.path() / "f");
  for (int i = 0; i < n; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "f/img_%d.%s", i, ext.c_str());  // unpadded: 10 sorts after 9
    ASSERT_TRUE(cv::imwrite(d / name, frame_of(i, 96, 64, type)));
  }
}

TEST(Footage, PngFolders8And16Bit) {
  for (int type : {CV_8U, CV_16U}) {
    TempDir d;
    write_folder(d, "png", type, 12);
    expect_frame_exact(d / "f", 12, 96, 64, type, 0.0, 100.0);
    EXPECT_EQ(open_footage(d / "f", {100.0})->info().bit_depth, type == CV_16U ? 16 : 8);
  }
}

TEST(Footage, TiffFolders8And16Bit) {
  for (int type : {CV_8U, CV_16U}) {
    TempDir d;
    write_folder(d, "tif", type, 12);
    expect_frame_exact(d / "f", 12, 96, 64, type, 0.0, 100.0);
  }
}

TEST(Footage, ImageFolderNeedsFpsOrAnFpsFile) {
  TempDir d;
  write_folder(d, "png", CV_8U, 3);
  EXPECT_THROW(open_footage(d / "f"), std::invalid_argument);
  std::ofstream(d / "f/fps") << "1250\n";
  auto r = open_footage(d / "f");
  EXPECT_DOUBLE_EQ(r->info().fps, 1250.0);
  EXPECT_EQ(r->info().fps_source, "fps file");
  std::ofstream(d / "f/fps") << "fast\n";
  EXPECT_THROW(open_footage(d / "f"), std::invalid_argument);
}

/// Frames that are there but cannot be read come as empty frames; `lost` lists them, and every other
/// frame must be its own source frame (bit-exact, or nearest within `tolerance` for a lossy codec).
void expect_lost_frames(FootageReader& r, int n, const std::set<int>& lost, double tolerance) {
  cv::Mat f;
  int i = 0;
  for (; r.read(f); ++i) {
    ASSERT_LT(i, n);
    EXPECT_EQ(f.empty(), lost.count(i) == 1) << "frame " << i;
    if (f.empty()) continue;
    if (f.channels() == 3) cv::cvtColor(f, f, cv::COLOR_BGR2GRAY);
    const double own = mean_abs_diff(f, frame_of(i, 96, 64, CV_8U));
    EXPECT_LE(own, tolerance) << "frame " << i;
    for (int j : {i - 1, i + 1})
      if (j >= 0 && j < n && tolerance > 0) {
        EXPECT_LT(own, mean_abs_diff(f, frame_of(j, 96, 64, CV_8U))) << "frame " << i;
      }
  }
  EXPECT_EQ(i, n);
}

/// A file missing from the numbering and a garbage PNG: both frames lost (empty), the others in
/// their places; the reader notes the gap.
TEST(Footage, MissingAndCorruptImagesAreLostFrames) {
  TempDir d;
  write_folder(d, "png", CV_8U, 8);
  fs::remove(d / "f/img_3.png");
  std::ofstream(d / "f/img_5.png", std::ios::trunc) << "not a png";
  auto r = open_footage(d / "f", {100.0});
  EXPECT_EQ(r->info().frame_count, 8);
  EXPECT_EQ(r->info().missing_files, 1);
  ASSERT_EQ(r->info().notes.size(), 1u);
  EXPECT_NE(r->info().notes[0].find("skips 1 number(s) (3)"), std::string::npos) << r->info().notes[0];
  expect_lost_frames(*r, 8, {3, 5}, 0.0);
  // Numbered in steps of 10 (0, 10, ...; 40 missing): the step is the numbering's.
  TempDir e;
  fs::create_directories(e.path() / "g");
  for (int i = 0; i < 7; ++i)
    if (i != 4) cv::imwrite(e / ("g/" + std::to_string(10 * i) + ".png"), frame_of(i, 96, 64, CV_8U));
  expect_lost_frames(*open_footage(e / "g", {100.0}), 7, {4}, 0.0);
  // No image decodes: an error.
  TempDir g;
  fs::create_directories(g.path() / "h");
  std::ofstream(g / "h/0.png") << "x";
  std::ofstream(g / "h/1.png") << "y";
  EXPECT_THROW(open_footage(g / "h", {100.0}), FootageError);
}

/// A corrupt frame in a video: the JPEG header of frame 10 of an MJPG .avi overwritten. OpenCV's
/// read fails on it and goes on with frame 11; the reader delivers frame 10 empty (lost) and the
/// rest in their places (frame 11's time stamp says 11), MJPG within 3 grey levels as above.
TEST(Footage, CorruptVideoFrameIsLost) {
  TempDir d;
  write_video(d / "a.avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 20, 500.0);
  std::ifstream in(d / "a.avi", std::ios::binary);
  std::vector<char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  std::vector<size_t> soi;  // the start of each JPEG: FF D8 FF
  for (size_t i = 0; i + 2 < b.size(); ++i)
    if (static_cast<unsigned char>(b[i]) == 0xFF && static_cast<unsigned char>(b[i + 1]) == 0xD8 && static_cast<unsigned char>(b[i + 2]) == 0xFF)
      soi.push_back(i);
  ASSERT_EQ(soi.size(), 20u);
  for (size_t i = soi[10]; i < soi[10] + 200; ++i) b[i] = 0x5A;
  std::ofstream(d / "c.avi", std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
  for (bool colour : {false, true}) {
    FootageOptions o;
    o.keep_colour = colour;
    auto r = open_footage(d / "c.avi", o);
    expect_lost_frames(*r, 20, {10}, 3.0);
    auto p = prefetch(open_footage(d / "c.avi", o));
    expect_lost_frames(*p, 20, {10}, 3.0);
  }
}

/// Frames 0, 1, ... as 1 x 1 images holding their number, each after a pause of 0-`max_pause_us`
/// (so the two threads of a prefetch interleave every way); a FootageError after `error_after` frames.
class CountingReader : public FootageReader {
 public:
  CountingReader(int frames, int error_after, int max_pause_us, unsigned seed)
      : frames_(frames), error_after_(error_after), max_pause_us_(max_pause_us), rng_(seed) {}
  bool read(cv::Mat& frame) override {
    if (max_pause_us_ > 0) std::this_thread::sleep_for(std::chrono::microseconds(rng_.uniform(0, max_pause_us_)));
    if (frames_read_ == error_after_) throw FootageError("damaged after " + std::to_string(frames_read_), frames_read_);
    if (frames_read_ == frames_) return false;
    frame = cv::Mat(1, 1, CV_32S, cv::Scalar(static_cast<double>(frames_read_)));
    ++frames_read_;
    return true;
  }
  bool fresh_frames() const override { return true; }

 private:
  int frames_, error_after_, max_pause_us_;
  cv::RNG rng_;
};

/// Frames 0, 1, ... as 1 x 1 images holding their number, written into the Mat it is given when
/// only that Mat holds its buffer (as flexid's video reader decodes), else into a new buffer; counts
/// the new buffers.
class InPlaceReader : public FootageReader {
 public:
  explicit InPlaceReader(int frames) : frames_(frames) {}
  bool read(cv::Mat& frame) override {
    if (frames_read_ == frames_) return false;
    if (!frame.u || __atomic_load_n(&frame.u->refcount, __ATOMIC_ACQUIRE) != 1) {
      frame = cv::Mat(1, 1, CV_32S);
      ++allocations;
    }
    frame.at<int>(0, 0) = static_cast<int>(frames_read_++);
    return true;
  }
  bool fresh_frames() const override { return true; }
  int allocations = 0;

 private:
  int frames_;
};

TEST(Footage, PrefetchReusesOnlyBuffersNobodyHolds) {
  // A reader that keeps every 10th frame and the last one: each frame it holds keeps its number to
  // the end, and the decoding thread fills the same few buffers (at most the queue's depth, the
  // frames held and two in hand-over), not one a frame.
  const size_t depth = 8;
  auto inner = std::make_unique<InPlaceReader>(500);
  const InPlaceReader* counts = inner.get();
  std::vector<cv::Mat> kept;
  {
    auto p = prefetch(std::move(inner), depth);
    cv::Mat f;
    for (int n = 0; p->read(f); ++n) {
      ASSERT_EQ(f.at<int>(0, 0), n);
      if (n % 10 == 0) kept.push_back(f);
    }
    for (size_t k = 0; k < kept.size(); ++k) EXPECT_EQ(kept[k].at<int>(0, 0), static_cast<int>(10 * k));
    EXPECT_LE(counts->allocations, static_cast<int>(depth + kept.size() + 3));
  }
  for (size_t k = 0; k < kept.size(); ++k) EXPECT_EQ(kept[k].at<int>(0, 0), static_cast<int>(10 * k));
}

TEST(Footage, PrefetchDeliversEveryFrameInOrderThenTheError) {
  // Every depth (1: no batch; 2, 3: odd; 16: the default) with the decoder and the reader each
  // pausing at random: all frames in order, the end or the error after the frames before it, and a
  // reader that stops early leaves (the destructor stops the decoder, waiting or not).
  for (const size_t depth : {1u, 2u, 3u, 16u})
    for (unsigned seed = 0; seed < 4; ++seed) {
      const bool fails = seed % 2 == 1;
      auto p = prefetch(std::make_unique<CountingReader>(200, fails ? 137 : -1, 50, seed), depth);
      cv::RNG rng(seed + 100);
      cv::Mat f;
      int n = 0;
      try {
        while (p->read(f)) {
          ASSERT_EQ(f.at<int>(0, 0), n) << depth << " " << seed;
          ++n;
          std::this_thread::sleep_for(std::chrono::microseconds(rng.uniform(0, 50)));
        }
        EXPECT_FALSE(fails) << depth << " " << seed;
      } catch (const FootageError& e) {
        EXPECT_TRUE(fails) << e.what();
        EXPECT_EQ(n, 137) << depth << " " << seed;
      }
      if (!fails) { EXPECT_EQ(n, 200) << depth << " " << seed; }
      auto early = prefetch(std::make_unique<CountingReader>(1000, -1, 0, seed), depth);
      for (int k = 0; k < 5; ++k) ASSERT_TRUE(early->read(f));
      std::this_thread::sleep_for(std::chrono::milliseconds(2));  // the decoder fills the queue and waits
    }
}

std::string cih_text(int w, int h, int bits, long frames, double rate, long step) {
  return "#Camera Information Header\r\nRecord Rate(fps) : " + std::to_string(static_cast<long>(rate)) +
         "\r\nTotal Frame : " + std::to_string(frames) + "\r\nSave Step : " + std::to_string(step) +
         "\r\nImage Width : " + std::to_string(w) + "\r\nImage Height : " + std::to_string(h) +
         "\r\nColor Type : Mono\r\nColor Bit : " + std::to_string(bits) + "\r\nFile Format : MRaw\r\nEND\r\n";
}

void write_mraw(const TempDir& d, int bits, int n, long truncate_to = -1) {
  std::ofstream(d / "rec.cih", std::ios::binary) << cih_text(96, 64, bits, n, 20000, 1);
  const PhotronHeader h = parse_cih(cih_text(96, 64, bits, n, 20000, 1));
  std::vector<uint8_t> buf(h.frame_bytes()), all;
  for (int i = 0; i < n; ++i) {
    cv::Mat f = frame_of(i, 96, 64, bits == 8 ? CV_8U : CV_16U);
    if (bits == 12) f.convertTo(f, CV_16U, 1.0 / 16.0);  // 12-bit values
    pack_mraw_frame(h, f, buf.data());
    all.insert(all.end(), buf.begin(), buf.end());
  }
  if (truncate_to >= 0) all.resize(static_cast<size_t>(truncate_to));
  std::ofstream(d / "rec.mraw", std::ios::binary).write(reinterpret_cast<const char*>(all.data()), static_cast<std::streamsize>(all.size()));
}

TEST(Footage, PhotronMraw8_12_16Bit) {
  for (int bits : {8, 12, 16}) {
    TempDir d;
    write_mraw(d, bits, 9);
    auto r = open_footage(d / "rec.cih");
    EXPECT_EQ(r->info().bit_depth, bits);
    EXPECT_EQ(r->info().frame_count, 9);
    EXPECT_DOUBLE_EQ(r->info().fps, 20000.0);
    cv::Mat f;
    int i = 0;
    while (r->read(f)) {
      cv::Mat want = frame_of(i, 96, 64, bits == 8 ? CV_8U : CV_16U);
      if (bits == 12) want.convertTo(want, CV_16U, 1.0 / 16.0);
      ASSERT_EQ(mean_abs_diff(f, want), 0.0) << bits << " bit, frame " << i;
      ++i;
    }
    EXPECT_EQ(i, 9);
  }
}

TEST(Footage, Mraw12BitPackingIsBigEndian) {
  // Two pixels 0xABC, 0x123 -> bytes AB C1 23 (independent of pack_mraw_frame).
  PhotronHeader h;
  h.width = 2, h.height = 1, h.color_bit = 12;
  const uint8_t bytes[3] = {0xAB, 0xC1, 0x23};
  cv::Mat f;
  unpack_mraw_frame(h, bytes, f);
  EXPECT_EQ(f.at<uint16_t>(0, 0), 0xABC);
  EXPECT_EQ(f.at<uint16_t>(0, 1), 0x123);
  h.color_bit = 16;
  const uint8_t b16[4] = {0x12, 0x34, 0xFE, 0x01};
  unpack_mraw_frame(h, b16, f);
  EXPECT_EQ(f.at<uint16_t>(0, 0), 0x1234);
  EXPECT_EQ(f.at<uint16_t>(0, 1), 0xFE01);
}

TEST(Footage, TruncatedMrawReportsTheWholeFramesBefore) {
  TempDir d;
  const long frame_bytes = 96 * 64 * 12 / 8;
  write_mraw(d, 12, 9, 5 * frame_bytes + 100);
  auto r = open_footage(d / "rec.mraw");  // the .mraw path finds its .cih
  cv::Mat f;
  int n = 0;
  try {
    while (r->read(f)) ++n;
    FAIL() << "no error";
  } catch (const FootageError& e) {
    EXPECT_EQ(e.frames_read(), 5);
  }
  EXPECT_EQ(n, 5);
}

TEST(Footage, TruncatedVideoIsAnError) {
  TempDir d;
  write_video(d / "a.avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 40, 500.0);
  fs::resize_file(d / "a.avi", fs::file_size(d / "a.avi") / 2);
  long frames_before = -1;
  try {
    auto r = open_footage(d / "a.avi");
    cv::Mat f;
    while (r->read(f)) {
    }
  } catch (const FootageError& e) {
    frames_before = e.frames_read();
  }
  EXPECT_GT(frames_before, 5);
  EXPECT_LT(frames_before, 40);
}

TEST(Footage, GarbageFileCannotBeOpened) {
  TempDir d;
  std::ofstream(d / "x.mp4") << "this is not a video";
  EXPECT_THROW(open_footage(d / "x.mp4"), FootageError);
  EXPECT_THROW(open_footage(d / "missing.avi"), FootageError);
}

// The real recording (tests/data/photron-sample/SOURCE.md): 75 frames of 640 x 40, 8 bit; Record Rate
// 15000 fps with Save Step 100 is 150 fps, and the reader says so. Frame 37's pixels are compared with
// the bytes at offset 37 * 640 * 40 of the .mraw, read here directly.
TEST(Footage, RealPhotronSample) {
  const std::string dir = std::string(FLEXID_SOURCE_DIR) + "/tests/data/photron-sample/";
  auto r = open_footage(dir + "data_showcase.cih");
  EXPECT_EQ(r->info().width, 640);
  EXPECT_EQ(r->info().height, 40);
  EXPECT_EQ(r->info().frame_count, 75);
  EXPECT_EQ(r->info().bit_depth, 8);
  EXPECT_DOUBLE_EQ(r->info().fps, 150.0);
  ASSERT_EQ(r->info().notes.size(), 1u);
  EXPECT_NE(r->info().notes[0].find("Save Step 100"), std::string::npos);
  std::ifstream raw(dir + "data_showcase.mraw", std::ios::binary);
  raw.seekg(37L * 640 * 40);
  std::vector<char> want(640 * 40);
  raw.read(want.data(), static_cast<std::streamsize>(want.size()));
  cv::Mat f;
  int n = 0;
  while (r->read(f)) {
    if (n == 37) {
      for (int k = 0; k < 640 * 40; ++k) ASSERT_EQ(f.data[k], static_cast<uint8_t>(want[static_cast<size_t>(k)])) << k;
    }
    ++n;
  }
  EXPECT_EQ(n, 75);
}

}  // namespace
}  // namespace flexid::tracker

namespace flexid::tracker {
namespace {

TEST(Footage, CihWithBadNumbersIsRefusedNamingTheKey) {
  const std::string good = "Record Rate(fps) : 1000\nTotal Frame : 3\nImage Width : 8\nImage Height : 4\nColor Type : Mono\nColor Bit : 8\n";
  EXPECT_NO_THROW(parse_cih(good));
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"Total Frame : 3", "Total Frame : 1e30"}, {"Image Width : 8", "Image Width : 8.5"},
           {"Color Bit : 8", "Color Bit : 10"}, {"Color Type : Mono", "Color Type : Color"}, {"Image Height : 4\n", ""}}) {
    std::string bad = good;
    bad.replace(bad.find(from), from.size(), to);
    try {
      parse_cih(bad);
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      const std::string key = from.substr(0, from.find(" :"));
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace flexid::tracker
