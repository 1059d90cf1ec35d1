#include "flexid/identify/free_decays.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "flexid/identify/fit_estimates.h"

namespace flexid::identify {

size_t FreeDecays::longest() const {
  size_t best = 0;
  for (size_t k = 1; k < decays.size(); ++k)
    if (decays[k].count > decays[best].count) best = k;
  return best;
}

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// sigma of white noise from the second differences of consecutive frames: x'' of a smooth motion
// is small there, and var(n_{i+1} - 2 n_i + n_{i-1}) = 6 sigma^2.
double noise_from_second_differences(const Signal& s) {
  std::vector<double> d;
  for (size_t i = 1; i + 1 < s.value.size(); ++i)
    if (s.frame[i + 1] - s.frame[i] == 1 && s.frame[i] - s.frame[i - 1] == 1)
      d.push_back(std::abs(s.value[i + 1] - 2 * s.value[i] + s.value[i - 1]));
  return 1.4826 * median(d) / std::sqrt(6.0);
}

struct Window {
  size_t first, last;  // samples [first, last)
  double amplitude;    // half the range
};

std::vector<Window> amplitude_windows(const Signal& s, double period, size_t from) {
  std::vector<Window> w;
  size_t a = from;
  while (a < s.t_s.size()) {
    size_t b = a;
    while (b < s.t_s.size() && s.t_s[b] < s.t_s[a] + period) ++b;
    if (b - a < 2) break;
    const auto mm = std::minmax_element(s.value.begin() + static_cast<long>(a), s.value.begin() + static_cast<long>(b));
    w.push_back({a, b, 0.5 * (*mm.second - *mm.first)});
    size_t next = a;
    while (next < s.t_s.size() && s.t_s[next] < s.t_s[a] + 0.5 * period) ++next;
    a = std::max(next, a + 1);
    if (b == s.t_s.size()) break;
  }
  return w;
}

// The start of the motion at or after sample `from`: when the first window is at rest (amplitude
// below the motion threshold), the last sample before the first departure from its rest level.
size_t motion_start(const Signal& s, const std::vector<Window>& w, double noise, const FreeDecayOptions& o,
                    std::string* reason) {
  *reason = w.front().first == 0 ? "record start" : "after an event";
  const double threshold = o.motion_threshold_noise * noise;
  if (w.front().amplitude > threshold) return w.front().first;
  std::vector<double> rest(s.value.begin() + static_cast<long>(w.front().first),
                           s.value.begin() + static_cast<long>(w.front().last));
  const double level = median(rest);
  for (size_t i = w.front().first; i < s.value.size(); ++i)
    if (std::abs(s.value[i] - level) > threshold) {
      // A release from rest starts smoothly: back to the last sample within 2 noise std of rest.
      while (i > w.front().first && std::abs(s.value[i - 1] - level) > 2.0 * noise) --i;
      *reason = "release";
      return i > w.front().first ? i - 1 : i;
    }
  return s.value.size();
}

}  // namespace

FreeDecays find_free_decays(const Signal& s, const FreeDecayOptions& o) {
  analyse_layout(s);
  FreeDecays R;
  R.noise_std = noise_from_second_differences(s);
  R.period_s = mean_crossing_period(s.t_s, s.value);
  const size_t n = s.value.size();
  if (!(R.period_s > 0.0) || n < 16) {
    R.decays.push_back({0, n, s.t_s.front(), s.t_s.back(), "record start", "record end"});
    return R;
  }
  const double noise = std::max(R.noise_std, 1e-12 * (std::abs(s.value.front()) + 1.0));
  size_t from = 0;
  std::optional<FreeDecay> longest_short;
  while (from < n) {
    const std::vector<Window> w = amplitude_windows(s, R.period_s, from);
    if (w.empty()) break;
    FreeDecay d;
    d.first = motion_start(s, w, noise, o, &d.start);
    if (d.first >= n) break;
    d.end = "record end";
    size_t end = n, below = 0;
    double smallest = INFINITY;
    for (const Window& x : w) {
      if (x.last <= d.first) continue;
      if (x.amplitude < o.floor_threshold_noise * noise) {
        if (++below == 2) {
          end = x.first;
          d.end = "noise floor";
          break;
        }
      } else {
        below = 0;
      }
      if (x.amplitude > o.event_growth * smallest && x.amplitude > o.motion_threshold_noise * noise) {
        end = x.first;
        d.end = "another event";
        break;
      }
      if (x.first >= d.first) smallest = std::min(smallest, x.amplitude);
    }
    d.count = end - d.first;
    d.start_s = s.t_s[d.first];
    d.end_s = s.t_s[end - 1];
    if (d.end_s - d.start_s >= o.min_cycles * R.period_s) {
      R.decays.push_back(d);
    } else if (!longest_short || d.count > longest_short->count) {
      longest_short = d;  // used when no decay is long enough: still better than the hold before it
    }
    if (d.end != "another event") break;
    // The next decay begins where the event's motion is largest (the second pluck's release).
    size_t peak = end;
    double big = 0.0;
    for (const Window& x : amplitude_windows(s, R.period_s, end)) {
      if (s.t_s[x.first] > s.t_s[end] + 2.0 * R.period_s) break;
      if (x.amplitude > big) big = x.amplitude, peak = x.first;
    }
    from = std::max(peak, end + 1);
  }
  if (R.decays.empty() && longest_short) R.decays.push_back(*longest_short);
  if (R.decays.empty()) R.decays.push_back({0, n, s.t_s.front(), s.t_s.back(), "record start", "record end"});
  return R;
}

}  // namespace flexid::identify
