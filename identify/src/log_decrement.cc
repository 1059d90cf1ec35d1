#include "flexid/identify/log_decrement.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

namespace flexid::identify {

double zeta_from_log_decrement(double d) { return d / std::sqrt(4 * M_PI * M_PI + d * d); }
double zeta_small_damping(double d) { return d / (2 * M_PI); }
double zeta_paper_printed(double d) { return d / (2 * M_PI) / std::sqrt(1 + d / (2 * M_PI)); }
double log_decrement_from_zeta(double z) {
  if (!(z > -1 && z < 1)) throw std::invalid_argument("log decrement: |zeta| must be below 1");
  return 2 * M_PI * z / std::sqrt(1 - z * z);
}
double log_decrement_two_peaks(double a1, double an, int n) {
  if (!(a1 > 0 && an > 0) || n < 2) throw std::invalid_argument("eq. (5): two positive peaks, n >= 2");
  return std::log(a1 / an) / (n - 1);
}
double zeta_plate_formula(double z1, double zn1, double wn, double t1, double tn1) {
  if (!(z1 > 0 && zn1 > 0 && wn > 0 && tn1 > t1)) throw std::invalid_argument("plate formula: positive peaks, t_(n+1) > t_1");
  return std::log(z1 / zn1) / (wn * (tn1 - t1));
}

std::vector<Peak> find_half_cycle_peaks(const Signal& s, const SignalLayout& L, const std::vector<double>& y,
                                        double f_hz, double threshold) {
  std::vector<Peak> out;
  const double per_period = 1.0 / (f_hz * L.step_s);
  const int w = std::max(1, static_cast<int>(std::lround(per_period / 12.0)));
  for (size_t g = 0; g < L.segments.size(); ++g) {
    const Segment seg = L.segments[g];
    const size_t end = seg.first + seg.count;
    int state = 0;  // sign of the current half-cycle, 0 before the first crossing
    bool started = false;  // a complete half-cycle begins only after the first crossing
    size_t best = seg.first;
    for (size_t i = seg.first; i < end; ++i) {
      const int sgn = y[i] > threshold ? 1 : (y[i] < -threshold ? -1 : 0);
      if (sgn != 0 && sgn != state) {
        if (state != 0 && started) {
          // The half-cycle of sign `state` ended: refine its extremum at `best`.
          const long lo = static_cast<long>(best) - w, hi = static_cast<long>(best) + w;
          if (lo >= static_cast<long>(seg.first) && hi < static_cast<long>(end)) {
            double S0 = 0, S1 = 0, S2 = 0, S3 = 0, S4 = 0, T0 = 0, T1 = 0, T2 = 0;
            for (long j = lo; j <= hi; ++j) {
              const double x = static_cast<double>(j - static_cast<long>(best)), v = y[static_cast<size_t>(j)];
              const double x2 = x * x;
              S0 += 1; S1 += x; S2 += x2; S3 += x2 * x; S4 += x2 * x2;
              T0 += v; T1 += x * v; T2 += x2 * v;
            }
            Eigen::Matrix3d A;
            A << S4, S3, S2, S3, S2, S1, S2, S1, S0;
            const Eigen::Vector3d c = A.ldlt().solve(Eigen::Vector3d(T2, T1, T0));
            const double c2 = c[0], c1 = c[1], c0 = c[2];
            if (std::isfinite(c2) && c2 * state < 0) {
              const double xv = -c1 / (2 * c2);
              if (std::abs(xv) <= w) out.push_back({s.t_s[best] + xv * L.step_s, c0 - c1 * c1 / (4 * c2), g});
            }
          }
        }
        if (state != 0) started = true;
        state = sgn;
        best = i;
      } else if (sgn == state && state != 0 && std::abs(y[i]) > std::abs(y[best])) {
        best = i;
      }
    }
  }
  return out;
}

namespace {
struct Line {
  double slope = 0, intercept = 0, slope_std = 0;
  bool ok = false;
};
/// Weighted least squares y = intercept + slope x; slope_std from the weighted residuals.
Line wls(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& w) {
  Line L;
  const size_t n = x.size();
  if (n < 3) return L;
  double W = 0, X = 0, Y = 0;
  for (size_t i = 0; i < n; ++i) { W += w[i]; X += w[i] * x[i]; Y += w[i] * y[i]; }
  X /= W; Y /= W;
  double Sxx = 0, Sxy = 0;
  for (size_t i = 0; i < n; ++i) { Sxx += w[i] * (x[i] - X) * (x[i] - X); Sxy += w[i] * (x[i] - X) * (y[i] - Y); }
  if (!(Sxx > 0)) return L;
  L.slope = Sxy / Sxx;
  L.intercept = Y - L.slope * X;
  double rss = 0;
  for (size_t i = 0; i < n; ++i) { const double r = y[i] - L.intercept - L.slope * x[i]; rss += w[i] * r * r; }
  // Effective count for normalised weights: s^2 = rss / (n - 2) with weights scaled to mean 1.
  const double s2 = rss / (static_cast<double>(n) - 2) * static_cast<double>(n) / W;
  L.slope_std = std::sqrt(s2 / (Sxx * static_cast<double>(n) / W));
  L.ok = true;
  return L;
}
}  // namespace

DecrementResult log_decrement_from_peaks(const std::vector<Peak>& pk, double fd, double wn, int max_bands) {
  if (pk.size() < 4) throw std::invalid_argument("log decrement: fewer than 4 peaks");
  DecrementResult R;
  R.peaks = static_cast<int>(pk.size());
  std::vector<double> t, la, w;
  for (const Peak& p : pk) {
    const double a = std::abs(p.value);
    t.push_back(p.t_s);
    la.push_back(std::log(a));
    w.push_back(a * a);
  }
  const Line L = wls(t, la, w);
  if (!L.ok) throw std::invalid_argument("log decrement: degenerate peak times");
  R.log_decrement = -L.slope / fd;
  R.log_decrement_std = L.slope_std / fd;
  R.zeta = zeta_from_log_decrement(R.log_decrement);
  R.zeta_std = R.log_decrement_std * 4 * M_PI * M_PI / std::pow(4 * M_PI * M_PI + R.log_decrement * R.log_decrement, 1.5);
  R.zeta_small_damping = zeta_small_damping(R.log_decrement);
  R.zeta_paper_printed = zeta_paper_printed(R.log_decrement);

  // Per cycle: same-sign peaks two half-cycles apart in one segment, about one period apart.
  const double T = 1.0 / fd;
  for (size_t i = 0; i + 2 < pk.size(); ++i) {
    const Peak &p = pk[i], &q = pk[i + 2];
    if (p.segment != q.segment || p.value * q.value <= 0) continue;
    const double dt = q.t_s - p.t_s;
    if (std::abs(dt - T) > 0.25 * T) continue;
    const double a = std::abs(p.value), b = std::abs(q.value);
    R.cycles.push_back({0.5 * (p.t_s + q.t_s), std::sqrt(a * b), std::log(a / b), 1.0 / dt});
  }
  // Eq. (5) and the plate formula over the longest run of positive peaks in one segment.
  {
    size_t best_first = 0, best_last = 0;
    for (size_t i = 0; i < pk.size(); ++i) {
      if (pk[i].value <= 0) continue;
      size_t last = i;
      for (size_t j = i + 1; j < pk.size() && pk[j].segment == pk[i].segment; ++j)
        if (pk[j].value > 0) last = j;
      if (pk[last].t_s - pk[i].t_s > pk[best_last].t_s - pk[best_first].t_s) { best_first = i; best_last = last; }
    }
    if (best_last > best_first) {
      const Peak &a = pk[best_first], &b = pk[best_last];
      const int n = 1 + static_cast<int>(std::lround((b.t_s - a.t_s) / T));
      if (n >= 2 && b.value > 0 && a.value > 0) {
        R.log_decrement_two_peaks = log_decrement_two_peaks(a.value, b.value, n);
        R.zeta_plate_formula = zeta_plate_formula(a.value, b.value, wn, a.t_s, b.t_s);
      }
    }
  }
  // Amplitude bands of equal width in ln A.
  const double lmax = *std::max_element(la.begin(), la.end()), lmin = *std::min_element(la.begin(), la.end());
  const int nb = std::max(1, std::min(max_bands, static_cast<int>(pk.size() / 8)));
  for (int bnd = 0; bnd < nb; ++bnd) {
    const double lo = lmin + (lmax - lmin) * bnd / nb, hi = lmin + (lmax - lmin) * (bnd + 1) / nb;
    std::vector<double> bt, bl, bw;
    for (size_t i = 0; i < pk.size(); ++i)
      if (la[i] >= lo && (la[i] < hi || (bnd == nb - 1 && la[i] <= hi))) { bt.push_back(t[i]); bl.push_back(la[i]); bw.push_back(w[i]); }
    if (bt.size() < 8) continue;
    const Line bl_fit = wls(bt, bl, bw);
    if (!bl_fit.ok) continue;
    AmplitudeBand B;
    B.amplitude_min = std::exp(lo);
    B.amplitude_max = std::exp(hi);
    B.peaks = static_cast<int>(bt.size());
    B.log_decrement = -bl_fit.slope / fd;
    B.log_decrement_std = bl_fit.slope_std / fd;
    B.zeta = zeta_from_log_decrement(B.log_decrement);
    B.zeta_std = B.log_decrement_std / (2 * M_PI);
    // Frequency from the per-cycle periods in the band.
    std::vector<double> fs;
    for (const CycleDecrement& c : R.cycles)
      if (std::log(c.amplitude) >= lo && std::log(c.amplitude) <= hi) fs.push_back(c.f_hz);
    if (fs.size() >= 2) {
      double m = 0, v = 0;
      for (double f : fs) m += f;
      m /= static_cast<double>(fs.size());
      for (double f : fs) v += (f - m) * (f - m);
      B.f_hz = m;
      // Consecutive cycle periods share peaks (negatively correlated errors): this is conservative.
      B.f_std_hz = std::sqrt(v / static_cast<double>(fs.size() - 1) / static_cast<double>(fs.size()));
    }
    R.bands.push_back(B);
  }
  R.cycles_per_window = 4;
  R.windows = sliding_window_decrements(pk, fd, R.cycles_per_window);
  return R;
}

std::vector<DecrementWindow> sliding_window_decrements(const std::vector<Peak>& pk, double fd, int cycles) {
  if (cycles < 1) throw std::invalid_argument("sliding_window_decrements: cycles_per_window must be >= 1");
  const size_t n = static_cast<size_t>(2 * cycles + 1);
  std::vector<DecrementWindow> out;
  for (size_t first = 0; first + n <= pk.size(); first += 2) {
    if (pk[first].segment != pk[first + n - 1].segment) continue;
    std::vector<double> t, la, w;
    double sum_la = 0.0, sum_t = 0.0;
    for (size_t i = first; i < first + n; ++i) {
      const double a = std::abs(pk[i].value);
      t.push_back(pk[i].t_s);
      la.push_back(std::log(a));
      w.push_back(a * a);
      sum_la += la.back();
      sum_t += pk[i].t_s;
    }
    const Line L = wls(t, la, w);
    if (!L.ok) continue;
    DecrementWindow W;
    W.t_s = sum_t / static_cast<double>(n);
    W.amplitude = std::exp(sum_la / static_cast<double>(n));
    W.peaks = static_cast<int>(n);
    W.log_decrement = -L.slope / fd;
    W.log_decrement_std = L.slope_std / fd;
    W.zeta = zeta_from_log_decrement(W.log_decrement);
    W.zeta_std = W.log_decrement_std * 4 * M_PI * M_PI /
                 std::pow(4 * M_PI * M_PI + W.log_decrement * W.log_decrement, 1.5);
    out.push_back(W);
  }
  return out;
}

}  // namespace flexid::identify
