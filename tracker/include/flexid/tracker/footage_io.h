// The codecs behind the footage readers and writers: video files (OpenCV's FFmpeg backend) and
// image files (OpenCV's imgcodecs). They live in the module libflexid_footage.so, loaded on first use,
// so that a process that never touches a video or an image does not load OpenCV's videoio and
// imgcodecs (about 245 shared libraries, 0.3 s at start-up). Looked for next to the executable, then
// in the install's libdir beside its bindir, then in the libdir flexid was configured for.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace flexid::tracker {

/// What a video container announces.
struct VideoProperties {
  int width = 0, height = 0;
  double frame_count = 0.0;  ///< as the container says; <= 0 when it does not
  double fps = 0.0;          ///< as the container says; may be 0 or not finite
};

/// A video file being decoded.
class VideoInput {
 public:
  virtual ~VideoInput() = default;
  virtual VideoProperties properties() const = 0;
  /// The next frame as decoded (8-bit BGR for colour video) into `frame`; false at the end or on a
  /// frame that cannot be decoded (a later read may go on after it).
  virtual bool read(cv::Mat& frame) = 0;
  /// The time stamp of the frame read last [ms] from the video's start (the container's); <= 0 or
  /// not finite when it does not say.
  virtual double position_ms() const = 0;
};

/// A video file being encoded, single-channel frames.
class VideoOutput {
 public:
  virtual ~VideoOutput() = default;
  virtual void write(const cv::Mat& frame) = 0;
  /// Finishes the file (the destructor does too).
  virtual void release() = 0;
};

enum class VideoCodec { motion_jpeg, ffv1, h264 };

/// The codecs, as the module provides them. Structs in, structs out; OpenCV's own exceptions
/// (cv::Exception, a std::exception) pass through as they would from OpenCV, except in read_image.
class FootageCodecs {
 public:
  virtual ~FootageCodecs() = default;
  /// nullptr when `path` cannot be opened as a video.
  virtual std::unique_ptr<VideoInput> open_video(const std::string& path) const = 0;
  /// nullptr when the encoder cannot be opened. Frames are grey, 8 bit.
  virtual std::unique_ptr<VideoOutput> create_video(const std::string& path, VideoCodec codec, double fps,
                                                    cv::Size size) const = 0;
  /// The image as stored (depth and channels unchanged); empty when it cannot be decoded.
  virtual cv::Mat read_image(const std::string& path) const = 0;
  /// Writes an image in the format its extension names; `png_compression` 0..9 for a PNG, or -1 for
  /// OpenCV's default. False on failure.
  virtual bool write_image(const std::string& path, const cv::Mat& image, int png_compression) const = 0;
  /// The image encoded in the format `ext` names (".png"); empty on failure.
  virtual std::vector<unsigned char> encode_image(const std::string& ext, const cv::Mat& image) const = 0;
};

/// The module cannot be loaded; the message names its path and the loader's reason.
class FootageModuleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The codecs: those given to use_footage_codecs(), otherwise the module's, loaded on the first call
/// (thread-safe). Throws FootageModuleError when the module cannot be loaded.
const FootageCodecs& footage_codecs();

/// Use `codecs` instead of the module (programs that link the implementation, flexid_footage_opencv,
/// directly). `codecs` must outlive every use.
void use_footage_codecs(const FootageCodecs* codecs);

/// The paths the module is looked for at, in order.
std::vector<std::string> footage_module_paths();

/// The module's file name and the C symbol it exports (returning `const FootageCodecs*`).
inline constexpr const char* kFootageModuleName = "libflexid_footage.so";
inline constexpr const char* kFootageModuleEntry = "flexid_footage_codecs_v1";

}  // namespace flexid::tracker
