#include "flexid/tracker/video_writer.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <vector>

#include <unistd.h>

#include "flexid/tracker/footage_io.h"

namespace flexid::tracker {

namespace fs = std::filesystem;

FootageWriter::FootageWriter(std::string path, double fps, cv::Size size, int bit_depth)
    : path_(std::move(path)), fps_(fps), size_(size), depth_(bit_depth) {
  if (!(fps > 0.0)) throw std::invalid_argument("the frame rate must be positive");
  if (bit_depth != 8 && bit_depth != 16) throw std::invalid_argument("bit depth must be 8 or 16");
  std::string dest = path_;
  while (dest.size() > 1 && dest.back() == '/') dest.pop_back();
  const bool trailing_slash = dest.size() != path_.size();
  path_ = dest;
  const fs::path p(dest);
  const std::string ext = p.extension().string();
  const std::string pid = std::to_string(static_cast<long>(::getpid()));
  if (trailing_slash || ext.empty()) {
    folder_ = true;
    format_ = "PNG folder";
    tmp_ = dest + ".tmp-" + pid;
    std::error_code ec;
    // Replace an existing folder only when it holds nothing but footage written like this.
    if (fs::exists(dest, ec)) {
      if (!fs::is_directory(dest, ec)) throw std::invalid_argument(dest + " exists and is not a folder");
      for (const auto& entry : fs::directory_iterator(dest, ec)) {
        const std::string name = entry.path().filename().string();
        if (name != "fps" && !(name.rfind("frame_", 0) == 0 && entry.path().extension() == ".png"))
          throw std::invalid_argument(dest + " holds other files than frames (" + name + "): not overwriting it");
      }
    }
    fs::remove_all(tmp_, ec);
    if (!fs::create_directories(tmp_, ec) || ec)
      throw std::runtime_error("cannot create the folder " + tmp_ + ": " + ec.message());
    return;
  }
  if (bit_depth != 8)
    throw std::invalid_argument("16-bit frames need a PNG folder (an output path ending in '/'); " + ext +
                                " holds 8 bit");
  VideoCodec codec = VideoCodec::motion_jpeg;
  if (ext == ".avi") {
    format_ = "Motion JPEG (.avi)";
  } else if (ext == ".mkv") {
    codec = VideoCodec::ffv1;
    format_ = "FFV1 (.mkv)";
  } else if (ext == ".mp4") {
    codec = VideoCodec::h264;
    format_ = "H.264 (.mp4)";
  } else {
    throw std::invalid_argument("unknown video extension '" + ext +
                                "': use .avi (Motion JPEG), .mkv (FFV1), .mp4 (H.264) or a folder path ending in '/'");
  }
  tmp_ = (p.parent_path() / (p.stem().string() + ".tmp-" + pid + ext)).string();
  video_ = footage_codecs().create_video(tmp_, codec, fps, size);
  if (!video_)
    throw std::runtime_error("cannot open a " + format_ + " encoder for " + path_ +
                             (ext == ".mp4" ? " (this OpenCV/FFmpeg build may lack H.264: try .mkv or .avi)" : ""));
}

FootageWriter::~FootageWriter() {
  if (committed_) return;
  video_.reset();
  std::error_code ec;
  fs::remove_all(tmp_, ec);
}

void FootageWriter::write(const cv::Mat& frame) {
  const int type = depth_ == 8 ? CV_8UC1 : CV_16UC1;
  if (frame.type() != type || frame.size() != size_)
    throw std::invalid_argument("frame of the wrong size or type for this footage");
  if (folder_) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06ld.png", frames_);
    const std::string file = (fs::path(tmp_) / name).string();
    if (!footage_codecs().write_image(file, frame, 6))
      throw std::runtime_error("cannot write " + file);
  } else {
    video_->write(frame);
  }
  ++frames_;
}

void FootageWriter::commit() {
  std::error_code ec;
  if (folder_) {
    std::ofstream f(fs::path(tmp_) / "fps");
    f.precision(17);
    f << fps_ << "\n";
    f.close();
    if (!f) throw std::runtime_error("cannot write the fps file in " + tmp_);
    fs::remove_all(path_, ec);
  } else {
    video_->release();
    video_.reset();
  }
  fs::rename(tmp_, path_, ec);
  if (ec) throw std::runtime_error("cannot move " + tmp_ + " onto " + path_ + ": " + ec.message());
  committed_ = true;
}

}  // namespace flexid::tracker
