// From a measured signal to its modes: spectrum (start values), damped-sinusoid fit (frequencies,
// damping ratios, standard errors), peak decrement (per cycle, per amplitude band), warnings.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "flexid/identify/damped_sinusoids.h"
#include "flexid/identify/log_decrement.h"
#include "flexid/identify/signal.h"
#include "flexid/identify/spectrum.h"
#include "flexid/identify/warning.h"

namespace flexid::identify {

struct IdentifyOptions {
  SpectrumOptions spectrum;
  DampedSinusoidOptions fit;
  /// A fitted mode is kept when its amplitude exceeds this many standard errors.
  double min_amplitude_snr = 5.0;
  /// When > 0 (the beam length), a first-mode amplitude above large_amplitude_fraction of it warns.
  double reference_length_m = 0.0;
  double large_amplitude_fraction = 0.05;
  /// The peak decrement needs the peaks' heights: at fewer samples per damped period than this the
  /// parabola through the samples near a peak misses its height by a phase-dependent amount (a
  /// false trend of damping with amplitude), and no decrement is given.
  double min_samples_per_period_for_decrement = 8.0;
};

struct ModeReport {
  FittedMode fit;                 ///< the headline values (f, zeta, log decrement, standard errors)
  double spectral_f_hz = 0.0;     ///< the spectrum's sub-bin peak (the fit's start)
  double spectral_peak_db = 0.0;  ///< its height above the noise floor
  bool possible_harmonic = false; ///< within 0.5 % of an integer multiple (>= 2) of mode 1
  int harmonic_order = 0;         ///< that multiple (2, 3, ...) when possible_harmonic; else 0
  bool has_decrement = false;     ///< enough clean half-cycle peaks for the peak method
  DecrementResult decrement;
  int decrement_peaks = 0;        ///< the clean half-cycle peaks found (fewer than 4: no decrement)
  std::string no_decrement_reason;  ///< why has_decrement is false
};

struct GapReport {
  long missing_frames = 0;
  int segments = 0;
  long spectrum_first_frame = 0;  ///< the gap-free segment the spectrum is taken from
  size_t spectrum_samples = 0;
  std::string method;             ///< what was done about the gaps, in words
};

struct Identification {
  size_t samples = 0;
  double sample_rate_hz = 0.0;
  double duration_s = 0.0;
  double spectrum_bin_hz = 0.0;
  GapReport gaps;
  std::vector<ModeReport> modes;  ///< sorted by frequency
  DampedSinusoidFit fit;          ///< the joint fit (offset, trend, noise, block length, iterations)
  /// Harmonics, large amplitude, amplitude-dependent damping or frequency, a missing peak decrement,
  /// negative damping, a joint fit that did not converge; `concerns` is "modes[K]" or "".
  std::vector<Warning> warnings;
};

/// Identification with reusable FFT plans (prepare() creates them; identify() reuses them for signals
/// up to that length and re-plans only for longer ones). Not thread-safe.
/// The start values come from three spectra: of the whole record and of its first quarter and
/// sixteenth (a fast-decaying higher mode is gone long before the Hann window of the whole record
/// opens up); a peak of a shorter spectrum is added when no longer one has a peak within its main lobe.
class Identifier {
 public:
  explicit Identifier(IdentifyOptions options = {});
  ~Identifier();
  /// Creates the FFTW plans for signals of up to `samples` samples.
  void prepare(size_t samples);
  /// Throws std::invalid_argument for a signal that cannot be identified (fewer than 16 samples,
  /// non-finite values, no oscillation of at least two cycles above the noise floor).
  Identification identify(const Signal& signal);
  const IdentifyOptions& options() const { return options_; }

 private:
  IdentifyOptions options_;
  struct StartPeak {
    SpectralPeak peak;
    double lobe_hz;  ///< the main-lobe half-width of the spectrum it came from
  };
  std::vector<StartPeak> spectral_peaks(const double* y, const unsigned char* valid, size_t n, double step_s,
                                        double* bin_hz);
  std::unique_ptr<SpectrumAnalyzer> spectra_[3];
  std::vector<std::vector<double>> work_modes_;
  std::vector<double> work_rest_;
  std::unique_ptr<DampedSinusoidWorkspace> fit_workspace_;
};

}  // namespace flexid::identify
