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

// A release from rest starts with zero velocity: the departure from the rest level grows as
// c (t - t_r)^2. t_r from a line through sqrt|departure| over the samples after `at_rest` (the last
// one within 2 noise std) in the first period / 20 (where 1 - cos(omega t) is quadratic to 1 %),
// weighted by |departure| (sqrt's noise is sigma / (2 sqrt|d|)); kept within [t(rest_from),
// t(at_rest + 1)]. Without 3 samples above 2 noise std or a rising line: t(at_rest).
double release_time(const Signal& s, size_t rest_from, size_t at_rest, double level, double noise, double period) {
  double sw = 0, st = 0, sy = 0, stt = 0, sty = 0;
  int used = 0;
  for (size_t k = at_rest + 1; k < s.value.size() && s.t_s[k] <= s.t_s[at_rest] + period / 20; ++k) {
    const double d = std::abs(s.value[k] - level);
    if (d <= 2.0 * noise) continue;
    const double y = std::sqrt(d), t = s.t_s[k] - s.t_s[at_rest];
    sw += d, st += d * t, sy += d * y, stt += d * t * t, sty += d * t * y;
    ++used;
  }
  const double det = sw * stt - st * st;
  if (used < 3 || !(det > 0)) return s.t_s[at_rest];
  const double slope = (sw * sty - st * sy) / det, intercept = (sy - slope * st) / sw;
  if (!(slope > 0)) return s.t_s[at_rest];
  const double t_r = s.t_s[at_rest] - intercept / slope;
  return std::clamp(t_r, s.t_s[rest_from], s.t_s[std::min(at_rest + 1, s.t_s.size() - 1)]);
}

struct MotionStart {
  size_t first;     // the first sample of the decay
  double start_s;   // when it starts: a release's estimated instant, else t(first)
};

// The start of the motion at or after sample `from`: when the first window is at rest (amplitude
// below the motion threshold), the release (release_time) before the first departure from its
// rest level; the decay's first sample is the first at or after it.
MotionStart motion_start(const Signal& s, const std::vector<Window>& w, double noise, double period,
                         const FreeDecayOptions& o, std::string* reason) {
  *reason = w.front().first == 0 ? "record start" : "after an event";
  const double threshold = o.motion_threshold_noise * noise;
  if (w.front().amplitude > threshold) return {w.front().first, s.t_s[w.front().first]};
  std::vector<double> rest(s.value.begin() + static_cast<long>(w.front().first),
                           s.value.begin() + static_cast<long>(w.front().last));
  const double level = median(rest);
  for (size_t i = w.front().first; i < s.value.size(); ++i)
    if (std::abs(s.value[i] - level) > threshold) {
      // Back to the last sample within 2 noise std of rest.
      while (i > w.front().first && std::abs(s.value[i - 1] - level) > 2.0 * noise) --i;
      *reason = "release";
      const size_t at_rest = i > w.front().first ? i - 1 : i;
      const double t_r = release_time(s, w.front().first, at_rest, level, noise, period);
      size_t first = at_rest;
      while (first + 1 < s.t_s.size() && s.t_s[first] < t_r) ++first;
      while (first > w.front().first && s.t_s[first - 1] >= t_r) --first;
      return {first, t_r};
    }
  return {s.value.size(), 0.0};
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
    const MotionStart start = motion_start(s, w, noise, R.period_s, o, &d.start);
    d.first = start.first;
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
    d.start_s = d.start == "release" ? start.start_s : s.t_s[d.first];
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
