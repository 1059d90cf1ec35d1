#include "flexid/tracker/repeated_frames.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace flexid::tracker {

namespace {

constexpr int kRowStep = 4;
constexpr size_t kRecent = 15;

// The mean |a - b| of two equally long buffers of 8- or 16-bit samples.
double mean_abs_difference(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b, int depth) {
  const int size = depth == CV_8U ? 1 : 2;
  const int n = static_cast<int>(a.size() / static_cast<size_t>(size));
  if (n == 0) return 0.0;
  const cv::Mat x(1, n, depth, const_cast<unsigned char*>(a.data())), y(1, n, depth, const_cast<unsigned char*>(b.data()));
  return cv::norm(x, y, cv::NORM_L1) / n;
}

}  // namespace

RepeatedFrames::RepeatedFrames(int bit_depth) : level_((std::ldexp(1.0, std::clamp(bit_depth, 8, 16)) - 1.0) / 255.0) {}

bool RepeatedFrames::next(const cv::Mat& frame) {
  if (frame.depth() != CV_8U && frame.depth() != CV_16U) throw std::invalid_argument("frames must be 8 or 16 bit");
  const size_t row_bytes = frame.cols * frame.elemSize();
  cur_.resize(static_cast<size_t>((frame.rows + kRowStep - 1) / kRowStep) * row_bytes);
  for (int y = 0, k = 0; y < frame.rows; y += kRowStep, ++k)
    std::memcpy(cur_.data() + static_cast<size_t>(k) * row_bytes, frame.ptr(y), row_bytes);
  bool repeated = false;
  if (prev_.size() == cur_.size()) {
    if (std::memcmp(prev_.data(), cur_.data(), cur_.size()) == 0) {
      repeated = true;
    } else {
      const double d = mean_abs_difference(cur_, prev_, frame.depth()) / level_;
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
  prev_.swap(cur_);
  return repeated;
}

}  // namespace flexid::tracker
