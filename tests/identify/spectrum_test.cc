// The FFTW spectrum's peaks: sub-bin accuracy across a bin, several peaks sorted, the noise floor.
#include "flexid/identify/spectrum.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace flexid::identify {
namespace {

std::vector<double> tone(size_t n, double fs, const std::vector<std::pair<double, double>>& f_amp, double noise,
                         unsigned seed, double offset = 0.0, double slope = 0.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, noise);
  std::vector<double> y(n);
  for (size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / fs;
    y[i] = offset + slope * t + (noise > 0 ? g(rng) : 0.0);
    for (const auto& [f, a] : f_amp) y[i] += a * std::cos(2 * M_PI * f * t + 0.7);
  }
  return y;
}

TEST(Spectrum, SubBinAccuracyAcrossABin) {
  // 4096 samples at 500 Hz: the unpadded bin is 0.122 Hz. For tones stepped through one bin (with an
  // offset and a trend, which the line removal takes out), the Gaussian interpolation of the
  // Hann-windowed, 2x zero-padded peak is within 1 % of the unpadded bin: far below it.
  const size_t n = 4096;
  const double fs = 500.0, bin = fs / n;
  SpectrumAnalyzer a(n, 2);
  double worst = 0;
  for (int j = 0; j <= 10; ++j) {
    const double f = 40 * bin + j * 0.1 * bin;
    const std::vector<double> y = tone(n, fs, {{f, 1.0}}, 0.0, 1, 0.3, -0.02);
    const auto p = a.peaks(y.data(), n, 1.0 / fs, SpectrumOptions{});
    ASSERT_EQ(p.size(), 1u) << f;
    worst = std::max(worst, std::abs(p[0].f_hz - f) / bin);
    EXPECT_NEAR(p[0].magnitude, 0.5, 0.5 * 0.16);  // Hann scalloping < 1.5 dB at 2x padding
  }
  std::printf("worst sub-bin error: %.4f bin\n", worst);
  EXPECT_LT(worst, 0.01);
}

TEST(Spectrum, SeveralPeaksSortedAboveTheNoiseFloor) {
  // Three tones 20, 40 and 46 dB apart in white noise: all found, sorted by frequency; pure noise
  // gives nothing (its largest bin of ~2000 is ~2.5x the median, far below the 20 dB threshold).
  const size_t n = 8192;
  const double fs = 1000.0;
  SpectrumAnalyzer a(n, 2);
  const std::vector<double> y = tone(n, fs, {{120.0, 0.05}, {4.3, 1.0}, {27.0, 0.01}}, 0.01, 3);
  const auto p = a.peaks(y.data(), n, 1.0 / fs, SpectrumOptions{});
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[0].f_hz, 4.3, 0.01);
  EXPECT_NEAR(p[1].f_hz, 27.0, 0.01);
  EXPECT_NEAR(p[2].f_hz, 120.0, 0.01);
  for (const auto& q : p) EXPECT_GT(q.floor_ratio_db, 20.0);
  const std::vector<double> noise = tone(n, fs, {}, 1.0, 4);
  EXPECT_TRUE(a.peaks(noise.data(), n, 1.0 / fs, SpectrumOptions{}).empty());
}

TEST(Spectrum, MissingFramesContributeNothing) {
  // Every 7th frame missing (its value garbage, never read): the peak of the valid samples' DFT
  // stays within 2 % of a bin.
  const size_t n = 4096;
  const double fs = 500.0, f = 12.34;
  std::vector<double> y = tone(n, fs, {{f, 1.0}}, 0.0, 1);
  std::vector<unsigned char> valid(n, 1);
  for (size_t i = 0; i < n; i += 7) {
    valid[i] = 0;
    y[i] = 1e30;
  }
  SpectrumAnalyzer a(n, 2);
  const auto p = a.peaks(y.data(), valid.data(), n, 1.0 / fs, SpectrumOptions{});
  ASSERT_GE(p.size(), 1u);
  EXPECT_NEAR(p[0].f_hz, f, 0.02 * fs / n);
}

}  // namespace
}  // namespace flexid::identify
