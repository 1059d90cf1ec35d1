// Footage in: video files (OpenCV's FFmpeg backend), folders of numbered images, Photron .cih/.mraw.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace flexid::tracker {

/// Damaged or unreadable footage. `frames_read` frames were delivered before the damage (0 when the
/// file could not be opened at all); a caller may keep them (`flexid track --partial`).
class FootageError : public std::runtime_error {
 public:
  FootageError(const std::string& what, long frames_read) : std::runtime_error(what), frames_read_(frames_read) {}
  long frames_read() const { return frames_read_; }

 private:
  long frames_read_;
};

struct FootageInfo {
  int width = 0, height = 0;
  int bit_depth = 8;         ///< significant bits per pixel: 8, 12 or 16 (12-bit Photron data is held in CV_16U)
  long frame_count = -1;     ///< frames the container announces; -1 when it does not say
  double fps = 0.0;          ///< frame rate the footage claims (0: none); an override replaces it
  std::string fps_source;    ///< where fps came from: "--fps", "container", "fps file", "cih Record Rate / Save Step"
  std::string format;        ///< "video (FFmpeg)", "image folder", "Photron MRAW"
  std::vector<std::string> notes;  ///< warnings worth telling the user (e.g. a Save Step)
  long missing_files = 0;    ///< image folder: numbers missing from the numbering (frames lost)
};

struct FootageOptions {
  double fps_override = 0.0;  ///< > 0: replaces the footage's frame rate
  /// Video frames as decoded (8-bit BGR) instead of grey: the tracker converts only the pixels it
  /// looks at, which saves a full-frame conversion per frame (`flexid track` uses this).
  bool keep_colour = false;
};

/// A sequence of single-channel frames, CV_8U (8-bit sources) or CV_16U (12- and 16-bit sources,
/// values as stored: 0..4095 for 12 bit). Colour video is converted to grey (BGR -> Y) unless
/// FootageOptions::keep_colour.
class FootageReader {
 public:
  virtual ~FootageReader() = default;
  const FootageInfo& info() const { return info_; }
  /// The next frame into `frame`; false at the regular end. An **empty** frame (true returned) is a
  /// frame that is there but cannot be read: a missing number in an image folder's numbering, an
  /// image that does not decode, a video frame that does not decode (the frames after it go on, at
  /// the index its container's time stamps give). Throws FootageError on damage that ends the
  /// footage (a file shorter than its header announces; no image of a folder decodes).
  virtual bool read(cv::Mat& frame) = 0;
  /// Frames delivered so far.
  long frames_read() const { return frames_read_; }
  /// Replaces the frame rate (the `--fps` override); notes the change when the footage claimed another.
  void override_fps(double fps);
  /// True when every read() returns a buffer of its own (not reused by the next read), so a consumer
  /// may keep it without a copy.
  virtual bool fresh_frames() const { return false; }

 protected:
  FootageInfo info_;
  long frames_read_ = 0;
};

/// Opens `path`: a directory of numbered .png/.tif/.tiff images (sorted by the last number in the
/// name; fps from the override or a file named `fps` in that directory holding one number), a
/// Photron .cih (its .mraw beside it, same stem), or a video file. Throws FootageError (frames 0)
/// when the footage cannot be opened, and std::invalid_argument when an image folder has no frame rate.
std::unique_ptr<FootageReader> open_footage(const std::string& path, const FootageOptions& options = {});

/// Wraps `reader` so that the next `depth` frames are decoded on a second thread while the caller
/// works on the current one. Each frame is a buffer of its own: the decoding thread reuses a buffer
/// only once nobody holds it any more (a frame the caller keeps is never written again). Errors are
/// re-thrown in order, after the frames before them.
std::unique_ptr<FootageReader> prefetch(std::unique_ptr<FootageReader> reader, size_t depth = 8);

}  // namespace flexid::tracker
