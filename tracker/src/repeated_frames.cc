#include "flexid/tracker/repeated_frames.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace flexid::tracker {

namespace {

constexpr int kExactRowStep = 4;   // rows compared byte for byte
constexpr int kNearRowStep = 16;   // rows whose mean absolute difference is taken
constexpr size_t kRecent = 15;

// Every step-th row of m, as a matrix header over its data.
cv::Mat every_row(const cv::Mat& m, int step) {
  return cv::Mat((m.rows + step - 1) / step, m.cols, m.type(), const_cast<uchar*>(m.data), m.step[0] * static_cast<size_t>(step));
}

}  // namespace

RepeatedFrames::RepeatedFrames(int bit_depth) : level_((std::ldexp(1.0, std::clamp(bit_depth, 8, 16)) - 1.0) / 255.0) {}

bool RepeatedFrames::next(const cv::Mat& frame) {
  if (frame.depth() != CV_8U && frame.depth() != CV_16U) throw std::invalid_argument("frames must be 8 or 16 bit");
  bool repeated = false;
  if (!prev_.empty() && prev_.size() == frame.size() && prev_.type() == frame.type()) {
    const size_t row_bytes = frame.cols * frame.elemSize();
    repeated = true;
    for (int y = 0; y < frame.rows && repeated; y += kExactRowStep) repeated = std::memcmp(frame.ptr(y), prev_.ptr(y), row_bytes) == 0;
    if (!repeated) {
      const cv::Mat a = every_row(frame, kNearRowStep), b = every_row(prev_, kNearRowStep);
      const double d = cv::norm(a, b, cv::NORM_L1) / (static_cast<double>(a.total()) * a.channels()) / level_;
      if (recent_.size() >= 5) {
        std::vector<double> r(recent_.begin(), recent_.end());
        std::nth_element(r.begin(), r.begin() + static_cast<long>(r.size() / 2), r.end());
        const double median = r[r.size() / 2];
        repeated = median >= 1.0 && d < 0.15 * median;
      }
      if (!repeated) {
        recent_.push_back(d);
        if (recent_.size() > kRecent) recent_.pop_front();
      }
    }
  }
  prev_ = frame;  // shared, not copied: the caller gives every frame a buffer of its own
  return repeated;
}

}  // namespace flexid::tracker
