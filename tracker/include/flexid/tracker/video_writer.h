// Footage out: single-channel frames to a video file or a folder of PNG images, appearing whole or
// not at all (written under a temporary name and renamed by commit()).
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace flexid::tracker {

class VideoOutput;

/// The container and codec, chosen by the path:
///   *.avi  Motion JPEG (FFmpeg), 8 bit;
///   *.mkv  FFV1 (lossless, FFmpeg), 8 bit; Matroska writes a random segment id, so two runs differ
///          in those bytes (the frames are the same);
///   *.mp4  H.264 (FFmpeg with libx264, where the build has it), 8 bit;
///   a path ending in '/' or without an extension: a folder of frame_000000.png, ... (8 or 16 bit)
///   and a file `fps` holding the frame rate (what the footage readers look for).
class FootageWriter {
 public:
  /// Throws std::invalid_argument for an unknown extension or a bit depth the format cannot hold,
  /// std::runtime_error when the encoder cannot be opened.
  FootageWriter(std::string path, double fps, cv::Size size, int bit_depth);
  FootageWriter(const FootageWriter&) = delete;
  FootageWriter& operator=(const FootageWriter&) = delete;
  /// Removes the temporary output unless commit() succeeded.
  ~FootageWriter();

  /// Appends a frame: CV_8U or CV_16U (per the bit depth), one channel, of the writer's size.
  void write(const cv::Mat& frame);
  /// Finishes the file and moves it onto the destination; throws std::runtime_error on failure.
  void commit();

  /// "Motion JPEG (.avi)", "FFV1 (.mkv)", "H.264 (.mp4)" or "PNG folder".
  const std::string& format() const { return format_; }
  long frames_written() const { return frames_; }

 private:
  std::string path_, tmp_, format_;
  bool folder_ = false, committed_ = false;
  double fps_;
  cv::Size size_;
  int depth_;
  long frames_ = 0;
  std::unique_ptr<VideoOutput> video_;  ///< the module's encoder (flexid/tracker/footage_io.h)
};

}  // namespace flexid::tracker
