// Photron FASTCAM raw recordings: the .cih text header and the .mraw frame data (8, 12, 16 bit).
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include <opencv2/core.hpp>

namespace flexid::tracker {

/// The fields of a .cih header that reading the .mraw needs. The frame rate of the stored frames is
/// record_rate_fps / save_step (a recording saved with Save Step 100 keeps every 100th frame).
struct PhotronHeader {
  int width = 0, height = 0;
  int color_bit = 8;        ///< bits per stored pixel: 8, 12 (packed) or 16
  long total_frames = 0;    ///< frames in the .mraw
  double record_rate_fps = 0.0;
  long save_step = 1;
  std::string color_type;   ///< "Mono" (colour recordings are refused)
  std::string file_format;  ///< "MRaw"
  std::map<std::string, std::string> fields;  ///< every "Key : Value" line as written

  double effective_fps() const { return save_step > 0 ? record_rate_fps / static_cast<double>(save_step) : 0.0; }
  size_t frame_bytes() const { return static_cast<size_t>(width) * height * color_bit / 8; }
};

/// Parses the text of a .cih file; throws std::invalid_argument naming the missing or bad key.
PhotronHeader parse_cih(const std::string& text);

/// Unpacks one frame of `h`'s layout from `data` (frame_bytes() bytes) into `out`: CV_8U for 8 bit,
/// CV_16U for 12 bit (two pixels in three bytes, big-endian: p0 = b0 << 4 | b1 >> 4,
/// p1 = (b1 & 15) << 8 | b2) and 16 bit (big-endian).
void unpack_mraw_frame(const PhotronHeader& h, const uint8_t* data, cv::Mat& out);

/// The inverse of unpack_mraw_frame (for writing test recordings): `frame` CV_8U or CV_16U.
void pack_mraw_frame(const PhotronHeader& h, const cv::Mat& frame, uint8_t* data);

}  // namespace flexid::tracker
