// The amplitude spectrum of a uniformly sampled signal (FFTW) and its peaks with sub-bin frequencies.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

namespace flexid::identify {

struct SpectrumOptions {
  int zero_padding = 2;            ///< the FFT length is the next power of 2 >= zero_padding * samples
  double peak_to_floor_db = 20.0;  ///< a peak must stand this far above the noise floor (the median magnitude)
  double dynamic_range_db = 60.0;  ///< ... and be no more than this below the largest peak
  int max_peaks = 4;               ///< the strongest ones are kept, then sorted by frequency
  double min_frequency_hz = 0.0;   ///< peaks below are ignored (besides the DC guard of 2 bins)
};

/// A peak of the Hann-windowed amplitude spectrum.
struct SpectralPeak {
  double f_hz = 0.0;       ///< sub-bin estimate: Gaussian (log-parabolic) interpolation of the 3 top bins
  double magnitude = 0.0;  ///< |X| at the top bin (window sum normalised: a sinusoid of amplitude a gives ~a/2)
  double floor_ratio_db = 0.0;  ///< 20 log10(magnitude / noise floor)
};

/// A reusable FFTW real-to-complex plan for signals of up to `max_samples` samples: create it once
/// (planning is the slow part), analyse many signals. Processing: least-squares line removed (mean
/// and trend), Hann window, zero padding, |X_k|, peaks. Not thread-safe (one analyser per thread).
class SpectrumAnalyzer {
 public:
  SpectrumAnalyzer(size_t max_samples, int zero_padding);
  ~SpectrumAnalyzer();
  SpectrumAnalyzer(const SpectrumAnalyzer&) = delete;
  SpectrumAnalyzer& operator=(const SpectrumAnalyzer&) = delete;

  size_t max_samples() const { return max_samples_; }
  size_t fft_size() const { return nfft_; }

  /// The spectrum of y[0..n) sampled every step_s (n <= max_samples) and its peaks.
  /// Throws std::invalid_argument when n exceeds the plan or is below 8.
  std::vector<SpectralPeak> peaks(const double* y, size_t n, double step_s, const SpectrumOptions& options);

  /// The same for a frame grid with missing frames (valid[i] == 0): the DFT of the valid samples
  /// only, sum over valid i of w_i (y_i - line) e^{-j omega t_i} (the line fitted to the valid ones);
  /// a missing frame contributes nothing, its y_i is not read.
  std::vector<SpectralPeak> peaks(const double* y, const unsigned char* valid, size_t n, double step_s,
                                  const SpectrumOptions& options);

  /// The last spectrum: magnitude of bin k at k * bin_hz(), k = 0 .. fft_size()/2.
  const std::vector<double>& magnitude() const { return mag_; }
  double bin_hz() const { return bin_hz_; }
  double noise_floor() const { return floor_; }

 private:
  size_t max_samples_, nfft_;
  double* in_ = nullptr;
  void* out_ = nullptr;  // fftw_complex*
  void* plan_ = nullptr; // fftw_plan
  std::vector<double> mag_, scratch_, window_;  // window_: the Hann window of the last length
  double bin_hz_ = 0.0, floor_ = 0.0;
};

}  // namespace flexid::identify
