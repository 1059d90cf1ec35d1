#include "flexid/identify/spectrum.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <fftw3.h>

namespace flexid::identify {

namespace {
size_t next_pow2(size_t n) {
  size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}
}  // namespace

SpectrumAnalyzer::SpectrumAnalyzer(size_t max_samples, int zero_padding) : max_samples_(max_samples) {
  if (max_samples < 8 || zero_padding < 1) throw std::invalid_argument("spectrum: at least 8 samples and padding >= 1");
  nfft_ = next_pow2(max_samples * static_cast<size_t>(zero_padding));
  in_ = fftw_alloc_real(nfft_);
  out_ = fftw_alloc_complex(nfft_ / 2 + 1);
  if (!in_ || !out_) throw std::bad_alloc();
  plan_ = fftw_plan_dft_r2c_1d(static_cast<int>(nfft_), in_, static_cast<fftw_complex*>(out_), FFTW_ESTIMATE);
  if (!plan_) throw std::runtime_error("spectrum: FFTW could not create a plan");
  mag_.resize(nfft_ / 2 + 1);
}

SpectrumAnalyzer::~SpectrumAnalyzer() {
  if (plan_) fftw_destroy_plan(static_cast<fftw_plan>(plan_));
  fftw_free(in_);
  fftw_free(out_);
}

std::vector<SpectralPeak> SpectrumAnalyzer::peaks(const double* y, size_t n, double step_s, const SpectrumOptions& o) {
  return peaks(y, nullptr, n, step_s, o);
}

std::vector<SpectralPeak> SpectrumAnalyzer::peaks(const double* y, const unsigned char* valid, size_t n, double step_s,
                                                  const SpectrumOptions& o) {
  if (n > max_samples_) throw std::invalid_argument("spectrum: " + std::to_string(n) + " samples exceed the plan's " +
                                                    std::to_string(max_samples_));
  if (n < 8) throw std::invalid_argument("spectrum: at least 8 samples are needed");
  // Least-squares line a + b (i - c) removed, Hann window applied.
  const double c = 0.5 * static_cast<double>(n - 1);
  double s0 = 0, sx = 0, sy = 0, sxy = 0, sxx = 0;
  for (size_t i = 0; i < n; ++i) {
    if (valid && !valid[i]) continue;
    const double x = static_cast<double>(i) - c;
    s0 += 1;
    sx += x;
    sy += y[i];
    sxy += x * y[i];
    sxx += x * x;
  }
  if (s0 < 8) throw std::invalid_argument("spectrum: at least 8 valid samples are needed");
  const double det = s0 * sxx - sx * sx;
  const double b = (s0 * sxy - sx * sy) / det, a = (sy - b * sx) / s0;
  if (window_.size() != n) {
    window_.resize(n);
    const double w0 = 2.0 * M_PI / static_cast<double>(n);
    for (size_t i = 0; i < n; ++i) window_[i] = 0.5 - 0.5 * std::cos(w0 * (static_cast<double>(i) + 0.5));
  }
  double wsum = 0;
  for (size_t i = 0; i < n; ++i) {
    if (valid && !valid[i]) {
      in_[i] = 0.0;
      continue;
    }
    const double w = window_[i];
    wsum += w;
    in_[i] = w * (y[i] - a - b * (static_cast<double>(i) - c));
  }
  std::fill(in_ + n, in_ + nfft_, 0.0);
  fftw_execute_dft_r2c(static_cast<fftw_plan>(plan_), in_, static_cast<fftw_complex*>(out_));
  const fftw_complex* X = static_cast<const fftw_complex*>(out_);
  const size_t nb = nfft_ / 2 + 1;
  const double inv = 1.0 / wsum;
  for (size_t k = 0; k < nb; ++k) mag_[k] = std::sqrt(X[k][0] * X[k][0] + X[k][1] * X[k][1]) * inv;
  bin_hz_ = 1.0 / (static_cast<double>(nfft_) * step_s);

  // Noise floor: the median magnitude (robust: the peaks occupy few bins), over every 4th bin.
  scratch_.clear();
  for (size_t k = 1; k < nb; k += 4) scratch_.push_back(mag_[k]);
  std::nth_element(scratch_.begin(), scratch_.begin() + scratch_.size() / 2, scratch_.end());
  floor_ = scratch_[scratch_.size() / 2];

  // Local maxima over +-4 original bins (the Hann main lobe is +-2 bins, its first sidelobes are
  // at +-2.5 and +-3.5), above both thresholds.
  const size_t pad = nfft_ / n;  // >= zero_padding (next power of 2)
  const size_t guard = std::max<size_t>(2, 4 * std::max<size_t>(pad, 1));
  const size_t kmin = std::max<size_t>(2 * pad + 1, static_cast<size_t>(std::ceil(o.min_frequency_hz / bin_hz_)));
  const double floor_thr = floor_ * std::pow(10.0, o.peak_to_floor_db / 20.0);
  std::vector<size_t> cand;
  for (size_t k = std::max<size_t>(kmin, 1); k + 1 < nb; ++k) {
    const double m = mag_[k];
    if (m < floor_thr) continue;
    bool is_max = true;
    const size_t lo = k > guard ? k - guard : 0, hi = std::min(nb - 1, k + guard);
    for (size_t j = lo; j <= hi && is_max; ++j)
      if (j != k && (mag_[j] > m || (mag_[j] == m && j < k))) is_max = false;
    if (is_max) cand.push_back(k);
  }
  double top = 0;
  for (size_t k : cand) top = std::max(top, mag_[k]);
  const double range_thr = top * std::pow(10.0, -o.dynamic_range_db / 20.0);
  std::vector<SpectralPeak> out;
  for (size_t k : cand) {
    if (mag_[k] < range_thr) continue;
    const double lm = std::log(std::max(mag_[k - 1], 1e-300)), l0 = std::log(mag_[k]),
                 lp = std::log(std::max(mag_[k + 1], 1e-300));
    const double den = lm - 2.0 * l0 + lp;
    const double d = den < 0 ? 0.5 * (lm - lp) / den : 0.0;
    out.push_back({(static_cast<double>(k) + std::clamp(d, -0.5, 0.5)) * bin_hz_, mag_[k],
                   20.0 * std::log10(mag_[k] / std::max(floor_, 1e-300))});
  }
  std::sort(out.begin(), out.end(), [](const SpectralPeak& p, const SpectralPeak& q) { return p.magnitude > q.magnitude; });
  if (out.size() > static_cast<size_t>(std::max(o.max_peaks, 0))) out.resize(static_cast<size_t>(std::max(o.max_peaks, 0)));
  std::sort(out.begin(), out.end(), [](const SpectralPeak& p, const SpectralPeak& q) { return p.f_hz < q.f_hz; });
  return out;
}

}  // namespace flexid::identify
