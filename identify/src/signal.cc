#include "flexid/identify/signal.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace flexid::identify {

size_t SignalLayout::longest_segment() const {
  size_t best = 0;
  for (size_t i = 1; i < segments.size(); ++i)
    if (segments[i].count > segments[best].count) best = i;
  return best;
}

SignalLayout analyse_layout(const Signal& s) {
  const size_t n = s.value.size();
  if (s.t_s.size() != n || s.frame.size() != n)
    throw std::invalid_argument("signal: t_s, value and frame must have the same length");
  if (n < 2) throw std::invalid_argument("signal: at least 2 samples are needed, got " + std::to_string(n));
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(s.value[i]) || !std::isfinite(s.t_s[i]))
      throw std::invalid_argument("signal: sample " + std::to_string(i) + " is not a finite number");
    if (i > 0 && (s.frame[i] <= s.frame[i - 1] || !(s.t_s[i] > s.t_s[i - 1])))
      throw std::invalid_argument("signal: frames and times must increase (sample " + std::to_string(i) + ")");
  }
  SignalLayout L;
  // On a uniform clock (t = frame / fps) the span gives the step to round-off; when some interval
  // departs from it by more than 1 %, the median of (t diff / frame diff) is used instead.
  const double span = (s.t_s.back() - s.t_s.front()) / static_cast<double>(s.frame.back() - s.frame.front());
  bool uniform = true;
  for (size_t i = 1; i < n && uniform; ++i) {
    const double st = (s.t_s[i] - s.t_s[i - 1]) / static_cast<double>(s.frame[i] - s.frame[i - 1]);
    uniform = std::abs(st / span - 1.0) < 1e-2;
  }
  if (uniform) {
    L.step_s = span;
  } else {
    std::vector<double> steps;
    steps.reserve(n - 1);
    for (size_t i = 1; i < n; ++i)
      steps.push_back((s.t_s[i] - s.t_s[i - 1]) / static_cast<double>(s.frame[i] - s.frame[i - 1]));
    std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2), steps.end());
    L.step_s = steps[steps.size() / 2];
  }
  Segment cur{0, 1};
  for (size_t i = 1; i < n; ++i) {
    if (s.frame[i] == s.frame[i - 1] + 1) {
      ++cur.count;
    } else {
      L.missing_frames += s.frame[i] - s.frame[i - 1] - 1;
      L.segments.push_back(cur);
      cur = {i, 1};
    }
  }
  L.segments.push_back(cur);
  return L;
}

}  // namespace flexid::identify
