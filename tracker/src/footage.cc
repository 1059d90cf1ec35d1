#include "flexid/tracker/footage.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/imgproc.hpp>
#include <pthread.h>

#include "flexid/tracker/footage_io.h"
#include "flexid/tracker/photron.h"

namespace fs = std::filesystem;

namespace flexid::tracker {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string fmt_fps(double f) {
  std::ostringstream o;
  o << f;
  return o.str();
}

void to_grey(const cv::Mat& in, cv::Mat& out) {
  if (in.channels() == 1) {
    out = in;
  } else if (in.channels() == 3) {
    cv::cvtColor(in, out, cv::COLOR_BGR2GRAY);
  } else if (in.channels() == 4) {
    cv::cvtColor(in, out, cv::COLOR_BGRA2GRAY);
  } else {
    throw std::invalid_argument("frames with " + std::to_string(in.channels()) + " channels are not supported");
  }
}

// ---- video files ------------------------------------------------------------------------------
// True when m is the only header holding its buffer (OpenCV counts the headers atomically; the
// acquire pairs with the release of the last other one let go, on whatever thread).
bool held_only_by(const cv::Mat& m) { return m.u && __atomic_load_n(&m.u->refcount, __ATOMIC_ACQUIRE) == 1; }

class VideoReader : public FootageReader {
 public:
  VideoReader(const std::string& path, bool keep_colour) : path_(path), keep_colour_(keep_colour) {
    // FFmpeg's own messages would break the one-line error of a damaged file: keep them to panics
    // unless the user asked for a level.
    ::setenv("OPENCV_FFMPEG_LOGLEVEL", "0", 0);
    cap_ = footage_codecs().open_video(path);
    if (!cap_) throw FootageError("cannot be opened as a video by OpenCV's FFmpeg backend", 0);
    const VideoProperties p = cap_->properties();
    info_.format = "video (FFmpeg)";
    info_.width = p.width;
    info_.height = p.height;
    info_.frame_count = p.frame_count > 0 ? static_cast<long>(std::llround(p.frame_count)) : -1;
    info_.fps = p.fps;
    if (!(info_.fps > 0.0 && std::isfinite(info_.fps))) info_.fps = 0.0;
    container_fps_ = info_.fps;
    info_.fps_source = "container";
  }
  bool read(cv::Mat& frame) override {
    if (pending_lost_ > 0 || held_) {  // frames that did not decode, then the one read after them
      if (pending_lost_ > 0) {
        --pending_lost_;
        frame = cv::Mat();
        ++frames_read_;
        return true;
      }
      held_ = false;
      return deliver(frame);
    }
    if (keep_colour_) own_buffer(frame);  // a buffer of its own for every frame: no copy downstream
    long failed = 0;
    while (!cap_->read(buf_) || buf_.empty()) {
      ++failed;
      const bool counted_out = info_.frame_count > 0 && frames_read_ + failed >= info_.frame_count;
      if (counted_out || failed > kMaxFailedReads || info_.frame_count <= 0) {
        if (info_.frame_count > 0 && frames_read_ < info_.frame_count)
          throw FootageError("the video ends after " + std::to_string(frames_read_) + " of the " +
                                 std::to_string(info_.frame_count) + " frames its container announces (truncated or damaged)",
                             frames_read_);
        return false;
      }
      if (keep_colour_) buf_ = cv::Mat();
    }
    if (failed == 0) return deliver(frame);
    // Frames that did not decode: as many as the time stamp of the one after them says (else one per
    // failed read); each is delivered empty (lost), then that frame.
    long lost = failed;
    const double ms = cap_->position_ms();
    if (container_fps_ > 0 && ms > 0 && std::isfinite(ms)) {
      const long index = std::lround(ms * container_fps_ / 1000.0);
      if (index > frames_read_ && index - frames_read_ <= 4 * failed + 16) lost = index - frames_read_;
    }
    pending_lost_ = lost - 1;
    held_ = true;
    frame = cv::Mat();
    ++frames_read_;
    return true;
  }
  bool fresh_frames() const override { return keep_colour_ && (buf_.empty() || buf_.depth() == CV_8U); }

 private:
  static constexpr long kMaxFailedReads = 64;  ///< failed reads in a row taken for the end (no frame count)
  // buf_ for the next colour frame: the caller's frame when nothing else holds it (the frame it
  // replaces: decoding into it keeps its pages), else a new buffer.
  void own_buffer(const cv::Mat& frame) {
    buf_ = cv::Mat();
    if (held_only_by(frame) && frame.data == frame.datastart && frame.isContinuous()) buf_ = frame;
  }
  /// buf_ as the next frame.
  bool deliver(cv::Mat& frame) {
    if (buf_.depth() != CV_8U && buf_.depth() != CV_16U)
      throw FootageError("frame " + std::to_string(frames_read_) + " has an unsupported pixel depth", frames_read_);
    if (keep_colour_ && buf_.depth() == CV_8U) {
      frame = buf_;
    } else {
      to_grey(buf_, grey_);
      frame = grey_;
    }
    if (!depth_known_) info_.bit_depth = frame.depth() == CV_16U ? 16 : 8, depth_known_ = true;
    ++frames_read_;
    return true;
  }
  std::string path_;
  bool keep_colour_;
  double container_fps_ = 0.0;
  long pending_lost_ = 0;
  bool held_ = false, depth_known_ = false;
  std::unique_ptr<VideoInput> cap_;
  cv::Mat buf_, grey_;
};

// ---- numbered image folders ----------------------------------------------------------------------
class ImageFolderReader : public FootageReader {
 public:
  ImageFolderReader(const std::string& dir, const FootageOptions& opt) {
    std::vector<std::pair<long long, fs::path>> files;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      if (!e.is_regular_file()) continue;
      const std::string ext = lower(e.path().extension().string());
      if (ext != ".png" && ext != ".tif" && ext != ".tiff") continue;
      const std::string stem = e.path().stem().string();
      size_t end = stem.find_last_of("0123456789");
      if (end == std::string::npos)
        throw FootageError("the image '" + e.path().filename().string() + "' has no frame number in its name", 0);
      size_t begin = end;
      while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1]))) --begin;
      if (end - begin >= 18)
        throw FootageError("the frame number in '" + e.path().filename().string() + "' has too many digits", 0);
      files.emplace_back(std::stoll(stem.substr(begin, end - begin + 1)), e.path());
    }
    if (ec) throw FootageError("cannot list the folder: " + ec.message(), 0);
    if (files.empty()) throw FootageError("the folder holds no .png, .tif or .tiff images", 0);
    std::sort(files.begin(), files.end());
    for (size_t i = 1; i < files.size(); ++i)
      if (files[i].first == files[i - 1].first)
        throw FootageError("two images carry the frame number " + std::to_string(files[i].first) + ": '" +
                               files[i - 1].second.filename().string() + "' and '" + files[i].second.filename().string() + "'",
                           0);
    number_frames(files);
    info_.format = "image folder";
    info_.frame_count = static_cast<long>(files_.size());
    const fs::path fps_file = fs::path(dir) / "fps";
    if (opt.fps_override <= 0.0) {
      std::ifstream in(fps_file);
      if (!in)
        throw std::invalid_argument("an image folder has no frame rate: give --fps F or put a file named 'fps' holding the frame rate in the folder");
      std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      char* endp = nullptr;
      const double f = std::strtod(text.c_str(), &endp);
      while (endp && *endp && std::isspace(static_cast<unsigned char>(*endp))) ++endp;
      if (!(f > 0.0 && std::isfinite(f)) || (endp && *endp))
        throw std::invalid_argument(fps_file.string() + ": expected one positive number (frames per second)");
      info_.fps = f;
      info_.fps_source = "fps file";
    }
    cv::Mat first;
    for (size_t i = 0; i < files_.size() && first.empty(); ++i) {
      if (!files_[i].empty() && load(i, first)) first_index_ = static_cast<long>(i);
    }
    if (first.empty()) throw FootageError("no image in the folder can be decoded", 0);
    info_.width = first.cols;
    info_.height = first.rows;
    info_.bit_depth = first.depth() == CV_16U ? 16 : 8;
    first_ = first;
  }
  bool read(cv::Mat& frame) override {
    const size_t i = static_cast<size_t>(frames_read_);
    if (i >= files_.size()) return false;
    if (frames_read_ == first_index_ && !first_.empty()) {
      frame = first_;
      first_.release();
    } else if (files_[i].empty() || !load(i, frame)) {
      frame = cv::Mat();  // a number missing from the numbering, or an image that does not decode: lost
    } else if (frame.cols != info_.width || frame.rows != info_.height || (frame.depth() == CV_16U) != (info_.bit_depth == 16)) {
      throw FootageError("the image '" + files_[i].filename().string() + "' differs in size or bit depth from the first",
                         frames_read_);
    }
    ++frames_read_;
    return true;
  }

 private:
  /// files_[k] is frame k's file, empty where the numbering skips a number. The numbering's step is
  /// its most common difference; when every difference is a multiple of it, frame k is the file
  /// numbered first + k step (missing numbers are lost frames, at most as many as there are files);
  /// otherwise frame k is the k-th file.
  void number_frames(const std::vector<std::pair<long long, fs::path>>& files) {
    std::map<long long, long> diffs;
    for (size_t i = 1; i < files.size(); ++i) ++diffs[files[i].first - files[i - 1].first];
    long long step = 1;
    long most = 0;
    for (const auto& [d, n] : diffs)
      if (n > most) step = d, most = n;
    const long long span = files.empty() ? 0 : (files.back().first - files.front().first) / step + 1;
    bool regular = !files.empty() && span <= 2 * static_cast<long long>(files.size());
    for (const auto& [d, n] : diffs) regular = regular && d % step == 0;
    if (!regular) {
      for (const auto& f : files) files_.push_back(f.second);
      return;
    }
    files_.assign(static_cast<size_t>(span), fs::path());
    for (const auto& f : files) files_[static_cast<size_t>((f.first - files.front().first) / step)] = f.second;
    info_.missing_files = static_cast<long>(span - static_cast<long long>(files.size()));
    if (info_.missing_files > 0) {
      std::string which;
      for (size_t k = 0, shown = 0; k < files_.size() && shown < 5; ++k)
        if (files_[k].empty()) which += (shown++ ? ", " : "") + std::to_string(files.front().first + static_cast<long long>(k) * step);
      info_.notes.push_back("the numbering skips " + std::to_string(info_.missing_files) + " number(s) (" + which +
                            (info_.missing_files > 5 ? ", ..." : "") + "): those frames are lost");
    }
  }
  /// False when the image cannot be decoded.
  bool load(size_t i, cv::Mat& out) {
    const cv::Mat m = footage_codecs().read_image(files_[i].string());
    if (m.empty()) return false;
    if (m.depth() != CV_8U && m.depth() != CV_16U)
      throw FootageError("the image '" + files_[i].filename().string() + "' is neither 8 nor 16 bit", frames_read_);
    to_grey(m, out);
    return true;
  }
  std::vector<fs::path> files_;
  cv::Mat first_;
  long first_index_ = 0;  ///< the first frame that decodes (first_ holds it until read)
};

// ---- Photron .cih + .mraw --------------------------------------------------------------------------
class PhotronReader : public FootageReader {
 public:
  explicit PhotronReader(const fs::path& cih) {
    std::ifstream hin(cih, std::ios::binary);
    if (!hin) throw FootageError("cannot be read", 0);
    std::string text((std::istreambuf_iterator<char>(hin)), std::istreambuf_iterator<char>());
    try {
      h_ = parse_cih(text);
    } catch (const std::invalid_argument& e) {
      throw FootageError(e.what(), 0);
    }
    fs::path mraw = cih;
    mraw.replace_extension(".mraw");
    if (!fs::exists(mraw)) {
      mraw.replace_extension(".MRAW");
      if (!fs::exists(mraw)) throw FootageError("no .mraw file beside the .cih header", 0);
    }
    in_.open(mraw, std::ios::binary);
    if (!in_) throw FootageError("cannot read " + mraw.filename().string(), 0);
    std::error_code ec;
    const auto bytes = fs::file_size(mraw, ec);
    available_ = ec ? 0 : static_cast<long>(bytes / h_.frame_bytes());
    info_.format = "Photron MRAW";
    info_.width = h_.width;
    info_.height = h_.height;
    info_.bit_depth = h_.color_bit;
    info_.frame_count = h_.total_frames;
    info_.fps = h_.effective_fps();
    info_.fps_source = "cih Record Rate / Save Step";
    if (h_.save_step != 1)
      info_.notes.push_back("the .cih says Record Rate " + fmt_fps(h_.record_rate_fps) + " fps and Save Step " +
                            std::to_string(h_.save_step) + ": the stored frames are every " + std::to_string(h_.save_step) +
                            "th of the recording, " + fmt_fps(info_.fps) + " fps");
    buf_.resize(h_.frame_bytes());
  }
  bool read(cv::Mat& frame) override {
    if (frames_read_ >= h_.total_frames) return false;
    if (frames_read_ >= available_ || !in_.read(reinterpret_cast<char*>(buf_.data()), static_cast<std::streamsize>(buf_.size())))
      throw FootageError("the .mraw holds " + std::to_string(available_) + " whole frames, the .cih announces " +
                             std::to_string(h_.total_frames) + " (truncated)",
                         frames_read_);
    unpack_mraw_frame(h_, buf_.data(), frame_);
    frame = frame_;
    ++frames_read_;
    return true;
  }

 private:
  PhotronHeader h_;
  std::ifstream in_;
  long available_ = 0;
  std::vector<uint8_t> buf_;
  cv::Mat frame_;
};

// ---- prefetching on a second thread ----------------------------------------------------------------
class PrefetchReader : public FootageReader {
 public:
  PrefetchReader(std::unique_ptr<FootageReader> inner, size_t depth)
      : inner_(std::move(inner)), depth_(std::max<size_t>(depth, 1)), batch_(std::min<size_t>(2, depth_)) {
    info_ = inner_->info();
    worker_ = std::thread([this] {
      pthread_setname_np(pthread_self(), "flexid-decode");  // for top -H, perf and debuggers
      run();
    });
  }
  ~PrefetchReader() override {
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
    }
    not_full_.notify_one();
    worker_.join();
  }
  // The two threads hand frames over without waking each other while frames flow: a reader that
  // finds the queue empty sleeps for about the time the decoder takes for a frame (its measured
  // pace) and looks again; the decoder wakes it only at the end of the footage. A decoder that
  // finds the queue full sleeps until two frames are taken (then the reader is the slower one).
  // Waking a sleeping thread costs a futex call and, in a virtual machine, an interrupt to the other
  // core, which lands on the decoding path; the reader's own timer does not. (Naps of 2, 4 and 8
  // frames' time: H.264's own decoding threads ran slower beside the bursts of tracking;
  // docs/performance.md.)
  bool read(cv::Mat& frame) override {
    std::unique_lock<std::mutex> l(m_);
    while (q_.empty() && !done_) {
      const auto nap = std::chrono::duration<double>(std::clamp(frame_interval_s_, 20e-6, 2e-3));
      not_empty_.wait_for(l, nap);
    }
    if (q_.empty()) {
      if (error_) std::rethrow_exception(error_);
      return false;
    }
    frame = std::move(q_.front());
    q_.pop_front();
    ++frames_read_;
    const bool wake = decoder_waits_ && q_.size() <= depth_ - batch_;
    l.unlock();
    if (wake) not_full_.notify_one();
    return true;
  }

 private:
  using Clock = std::chrono::steady_clock;
  // A buffer for the next frame: one of the decoder's own that nobody holds any more (the reader
  // and whoever it handed the frame to have let it go), or none (the reader allocates). Decoding
  // into the same few buffers keeps their pages: buffers freed by the tracking thread and allocated
  // anew by this one were returned to the system and faulted in again, and the TLB shootdown of
  // returning them interrupts the other core (a virtual machine's costliest interrupt;
  // docs/performance.md).
  cv::Mat take_buffer() {
    for (size_t i = 0; i < pool_.size(); ++i) {
      if (!held_only_by(pool_[i])) continue;
      cv::Mat b = std::move(pool_[i]);
      pool_[i] = std::move(pool_.back());
      pool_.pop_back();
      return b;
    }
    return cv::Mat();
  }
  void run() {
    try {
      Clock::time_point last = Clock::now();
      while (true) {
        {
          std::unique_lock<std::mutex> l(m_);
          if (q_.size() >= depth_) {
            decoder_waits_ = true;
            not_full_.wait(l, [this] { return q_.size() <= depth_ - batch_ || stop_; });
            decoder_waits_ = false;
            last = Clock::now();  // the pace of decoding, not of waiting
          }
          if (stop_) break;
        }
        cv::Mat f;
        if (inner_->fresh_frames()) f = take_buffer();  // such a reader decodes into a Mat only it holds
        if (!inner_->read(f)) break;
        if (!inner_->fresh_frames()) {  // the reader's buffer serves its next read: a copy of our own
          cv::Mat own = take_buffer();
          f.copyTo(own);
          f = std::move(own);
        }
        if (f.u) pool_.push_back(f);
        const Clock::time_point now = Clock::now();
        const double dt = std::chrono::duration<double>(now - last).count();
        last = now;
        std::lock_guard<std::mutex> l(m_);
        q_.push_back(std::move(f));
        // The decoder's pace: a running mean over about eight frames.
        frame_interval_s_ = frames_decoded_++ == 0 ? dt : frame_interval_s_ + 0.125 * (dt - frame_interval_s_);
      }
    } catch (...) {
      std::lock_guard<std::mutex> l(m_);
      error_ = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> l(m_);
      done_ = true;
    }
    not_empty_.notify_one();
  }
  std::unique_ptr<FootageReader> inner_;
  size_t depth_, batch_;
  std::thread worker_;
  std::mutex m_;
  std::condition_variable not_empty_, not_full_;
  std::deque<cv::Mat> q_;
  bool decoder_waits_ = false;
  std::vector<cv::Mat> pool_;  ///< the decoder's buffers (its thread only)
  double frame_interval_s_ = 1e-3;
  long frames_decoded_ = 0;
  bool stop_ = false, done_ = false;
  std::exception_ptr error_;
};

}  // namespace

std::unique_ptr<FootageReader> prefetch(std::unique_ptr<FootageReader> reader, size_t depth) {
  return std::make_unique<PrefetchReader>(std::move(reader), depth);
}

void FootageReader::override_fps(double fps) {
  if (info_.fps > 0.0 && std::abs(info_.fps - fps) > 1e-9 * fps)
    info_.notes.push_back("--fps " + fmt_fps(fps) + " replaces the " + fmt_fps(info_.fps) + " fps of the " + info_.fps_source);
  info_.fps = fps;
  info_.fps_source = "--fps";
}

std::unique_ptr<FootageReader> open_footage(const std::string& path, const FootageOptions& opt) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw FootageError("no such file or folder", 0);
  std::unique_ptr<FootageReader> r;
  const std::string ext = lower(fs::path(path).extension().string());
  if (fs::is_directory(path, ec)) {
    r = std::make_unique<ImageFolderReader>(path, opt);
  } else if (ext == ".cih") {
    r = std::make_unique<PhotronReader>(path);
  } else if (ext == ".mraw") {
    fs::path cih = path;
    cih.replace_extension(".cih");
    if (!fs::exists(cih)) throw FootageError("no .cih header beside the .mraw file", 0);
    r = std::make_unique<PhotronReader>(cih);
  } else {
    r = std::make_unique<VideoReader>(path, opt.keep_colour);
  }
  if (opt.fps_override > 0.0) r->override_fps(opt.fps_override);
  return r;
}

}  // namespace flexid::tracker
