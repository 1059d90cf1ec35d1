#include "flexid/tracker/repeated_frames.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace flexid::tracker {

namespace {

constexpr int kExactRowStep = 4;   // rows compared byte for byte
constexpr int kNearRowStep = 16;   // rows whose mean absolute difference is taken
constexpr size_t kRecent = 15;

// Sum of |a_i - b_i| over n samples in Acc. The compiler turns the 8-bit loop with a 32-bit sum
// into SAD instructions (cv::norm's NORM_L1 on the same rows took 29 us a 640 x 560 colour frame,
// this 2-3 us).
template <typename Acc, typename P>
Acc sum_abs_diff(const P* a, const P* b, size_t n) {
  Acc s = 0;
  for (size_t i = 0; i < n; ++i) s += static_cast<Acc>(std::abs(static_cast<int>(a[i]) - static_cast<int>(b[i])));
  return s;
}

// The mean absolute difference of every step-th row of a and b (same size and type).
double mean_abs_diff_of_rows(const cv::Mat& a, const cv::Mat& b, int step) {
  const size_t n = static_cast<size_t>(a.cols) * static_cast<size_t>(a.channels());
  uint64_t s = 0, rows = 0;
  for (int y = 0; y < a.rows; y += step, ++rows)
    s += a.depth() == CV_8U ? sum_abs_diff<uint32_t>(a.ptr<uchar>(y), b.ptr<uchar>(y), n)  // <= 255 n: rows under 16 MB
                            : sum_abs_diff<uint64_t>(a.ptr<ushort>(y), b.ptr<ushort>(y), n);
  return static_cast<double>(s) / (static_cast<double>(rows) * static_cast<double>(n));
}

}  // namespace

RepeatedFrames::RepeatedFrames(int bit_depth) : level_((std::ldexp(1.0, std::clamp(bit_depth, 8, 16)) - 1.0) / 255.0) {}

bool RepeatedFrames::next(const cv::Mat& frame) {
  if (frame.depth() != CV_8U && frame.depth() != CV_16U) throw std::invalid_argument("frames must be 8 or 16 bit");
  bool repeated = false;
  if (!prev_.empty() && prev_.size() == frame.size() && prev_.type() == frame.type()) {
    // The near rule's rows first: they are among the exact rule's, so a difference there settles
    // that the frame is no exact repeat (a codec's skipped blocks leave long runs of equal rows,
    // which comparing every 4th row from the top would scan first).
    static_assert(kNearRowStep % kExactRowStep == 0);
    const double d = mean_abs_diff_of_rows(frame, prev_, kNearRowStep) / level_;
    if (d == 0.0) {
      const size_t row_bytes = frame.cols * frame.elemSize();
      repeated = true;
      for (int y = 0; y < frame.rows && repeated; y += kExactRowStep)
        repeated = y % kNearRowStep == 0 || std::memcmp(frame.ptr(y), prev_.ptr(y), row_bytes) == 0;
    }
    if (!repeated) {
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
