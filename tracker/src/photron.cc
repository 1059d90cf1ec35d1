#include "flexid/tracker/photron.h"

#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace flexid::tracker {

namespace {
std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

const std::string& field(const PhotronHeader& h, const std::string& key) {
  auto it = h.fields.find(key);
  if (it == h.fields.end()) throw std::invalid_argument("the .cih header has no '" + key + "' line");
  return it->second;
}

double number(const PhotronHeader& h, const std::string& key) {
  const std::string& v = field(h, key);
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (end == v.c_str() || trim(end) != "") throw std::invalid_argument("the .cih key '" + key + "' is not a number: '" + v + "'");
  return x;
}
long whole(const PhotronHeader& h, const std::string& key, double lo, double hi) {
  const double x = number(h, key);
  if (!(x >= lo && x <= hi) || x != static_cast<double>(static_cast<long>(x)))
    throw std::invalid_argument("the .cih key '" + key + "' must be a whole number from " + std::to_string(static_cast<long>(lo)) +
                                " to " + std::to_string(static_cast<long>(hi)));
  return static_cast<long>(x);
}
}  // namespace

PhotronHeader parse_cih(const std::string& text) {
  PhotronHeader h;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    if (line == "END") continue;
    const size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::string key = trim(line.substr(0, colon));
    if (!h.fields.count(key)) h.fields[key] = trim(line.substr(colon + 1));  // the first occurrence wins
  }
  h.width = static_cast<int>(whole(h, "Image Width", 1, 65536));
  h.height = static_cast<int>(whole(h, "Image Height", 1, 65536));
  h.color_bit = static_cast<int>(whole(h, "Color Bit", 1, 64));
  h.total_frames = whole(h, "Total Frame", 0, 1e12);
  h.record_rate_fps = number(h, "Record Rate(fps)");
  h.save_step = h.fields.count("Save Step") ? whole(h, "Save Step", 1, 1e12) : 1;
  h.color_type = field(h, "Color Type");
  h.file_format = h.fields.count("File Format") ? h.fields["File Format"] : "MRaw";
  if (h.width <= 0 || h.height <= 0) throw std::invalid_argument("the .cih image size is not positive");
  // 64 Mpx (e.g. 8192 x 8192), far beyond any high-speed camera: a frame buffer is allocated for it.
  if (static_cast<long long>(h.width) * h.height > (1ll << 26))
    throw std::invalid_argument("the .cih image size " + std::to_string(h.width) + " x " + std::to_string(h.height) +
                                " px is more than 64 Mpx (the header is damaged?)");
  if (h.color_bit != 8 && h.color_bit != 12 && h.color_bit != 16)
    throw std::invalid_argument("the .cih 'Color Bit' is " + std::to_string(h.color_bit) + " (8, 12 or 16 supported)");
  if (h.color_bit == 12 && (static_cast<long>(h.width) * h.height) % 2 != 0)
    throw std::invalid_argument("a 12-bit .mraw needs an even number of pixels per frame");
  if (h.color_type != "Mono") throw std::invalid_argument("the .cih 'Color Type' is '" + h.color_type + "' (only Mono is supported)");
  if (h.file_format != "MRaw" && h.file_format != "MRAW" && h.file_format != "mraw")
    throw std::invalid_argument("the .cih 'File Format' is '" + h.file_format + "' (only MRaw is supported)");
  if (h.total_frames < 0) throw std::invalid_argument("the .cih 'Total Frame' is negative");
  if (!(h.record_rate_fps > 0.0)) throw std::invalid_argument("the .cih 'Record Rate(fps)' is not positive");
  if (h.save_step < 1) throw std::invalid_argument("the .cih 'Save Step' is not positive");
  return h;
}

void unpack_mraw_frame(const PhotronHeader& h, const uint8_t* data, cv::Mat& out) {
  const size_t n = static_cast<size_t>(h.width) * h.height;
  if (h.color_bit == 8) {
    out.create(h.height, h.width, CV_8U);
    std::copy(data, data + n, out.ptr<uint8_t>());
    return;
  }
  out.create(h.height, h.width, CV_16U);
  uint16_t* p = out.ptr<uint16_t>();
  if (h.color_bit == 16) {
    for (size_t i = 0; i < n; ++i) p[i] = static_cast<uint16_t>(data[2 * i] << 8 | data[2 * i + 1]);
  } else {
    for (size_t i = 0; i < n / 2; ++i) {
      const uint8_t* b = data + 3 * i;
      p[2 * i] = static_cast<uint16_t>(b[0] << 4 | b[1] >> 4);
      p[2 * i + 1] = static_cast<uint16_t>((b[1] & 15) << 8 | b[2]);
    }
  }
}

void pack_mraw_frame(const PhotronHeader& h, const cv::Mat& frame, uint8_t* data) {
  CV_Assert(frame.rows == h.height && frame.cols == h.width && frame.isContinuous());
  const size_t n = static_cast<size_t>(h.width) * h.height;
  if (h.color_bit == 8) {
    CV_Assert(frame.type() == CV_8U);
    std::copy(frame.ptr<uint8_t>(), frame.ptr<uint8_t>() + n, data);
    return;
  }
  CV_Assert(frame.type() == CV_16U);
  const uint16_t* p = frame.ptr<uint16_t>();
  if (h.color_bit == 16) {
    for (size_t i = 0; i < n; ++i) data[2 * i] = static_cast<uint8_t>(p[i] >> 8), data[2 * i + 1] = static_cast<uint8_t>(p[i] & 255);
  } else {
    for (size_t i = 0; i < n / 2; ++i) {
      const unsigned a = p[2 * i] & 0xFFF, b = p[2 * i + 1] & 0xFFF;
      data[3 * i] = static_cast<uint8_t>(a >> 4);
      data[3 * i + 1] = static_cast<uint8_t>((a & 15) << 4 | b >> 8);
      data[3 * i + 2] = static_cast<uint8_t>(b & 255);
    }
  }
}

}  // namespace flexid::tracker
