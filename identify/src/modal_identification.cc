#include "flexid/identify/modal_identification.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace flexid::identify {

Identifier::Identifier(IdentifyOptions o) : options_(o) {}
Identifier::~Identifier() = default;

void Identifier::prepare(size_t samples) {
  if (spectra_[0] && spectra_[0]->max_samples() >= samples) return;
  for (int level = 0; level < 3; ++level)
    spectra_[level] =
        std::make_unique<SpectrumAnalyzer>(std::max<size_t>(samples >> (2 * level), 8), options_.spectrum.zero_padding);
}

std::vector<Identifier::StartPeak> Identifier::spectral_peaks(const double* y, const unsigned char* valid, size_t n,
                                                              double dt, double* bin_hz) {
  prepare(n);
  std::vector<StartPeak> all;
  for (int level = 0; level < 3; ++level) {
    const size_t len = n >> (2 * level);
    if (level > 0 && len < 64) break;
    SpectrumAnalyzer& a = *spectra_[level];
    std::vector<SpectralPeak> pk;
    try {
      pk = valid ? a.peaks(y, valid, len, dt, options_.spectrum) : a.peaks(y, len, dt, options_.spectrum);
    } catch (const std::invalid_argument&) {
      if (level == 0) throw;
      continue;  // too few valid samples in the prefix
    }
    if (level == 0) *bin_hz = a.bin_hz();
    const double lobe_hz = 2.0 / (static_cast<double>(len) * dt);  // Hann: +-2 bins of the unpadded length
    for (const SpectralPeak& p : pk) {
      bool known = false;
      for (const StartPeak& q : all) known = known || std::abs(p.f_hz - q.peak.f_hz) < std::max(lobe_hz, q.lobe_hz);
      if (!known) all.push_back({p, lobe_hz});
    }
  }
  if (all.size() > static_cast<size_t>(options_.spectrum.max_peaks)) all.resize(static_cast<size_t>(options_.spectrum.max_peaks));
  std::sort(all.begin(), all.end(), [](const StartPeak& a, const StartPeak& b) { return a.peak.f_hz < b.peak.f_hz; });
  return all;
}

namespace {
std::string fmt(double v, int prec = 4) {
  std::ostringstream s;
  s.precision(prec);
  s << v;
  return s.str();
}

/// The record's size, rate, duration and gap counts.
Identification describe_signal(const Signal& s, const SignalLayout& L) {
  Identification R;
  R.samples = s.value.size();
  R.sample_rate_hz = 1.0 / L.step_s;
  R.duration_s = s.t_s.back() - s.t_s.front();
  R.gaps.missing_frames = L.missing_frames;
  R.gaps.segments = static_cast<int>(L.segments.size());
  return R;
}

/// What the fit and the decrement do across the gaps, in words.
std::string fit_words(const SignalLayout& L) {
  return "the damped-sinusoid fit uses every valid sample at its own time across all " +
         std::to_string(L.segments.size()) +
         " segments; peaks for the decrement are taken within segments, no cycle spans a gap";
}

/// The gap report when the spectrum is taken from the longest gap-free segment.
void segment_gaps(const Signal& s, const SignalLayout& L, const Segment& longest, GapReport* g) {
  g->spectrum_first_frame = s.frame[longest.first];
  g->spectrum_samples = longest.count;
  g->method = L.segments.size() == 1
                  ? "no gaps"
                  : "nothing filled: the spectrum (start values only) is taken from the longest gap-free segment (" +
                        std::to_string(longest.count) + " samples from frame " +
                        std::to_string(s.frame[longest.first]) + "); " + fit_words(L);
}

/// The valid samples on the whole frame grid (missing frames 0 and not valid) and the gap report for
/// their DFT; throws when they are too sparse.
void frame_grid(const Signal& s, const SignalLayout& L, std::vector<double>* y, std::vector<unsigned char>* valid,
                GapReport* g) {
  const size_t grid = static_cast<size_t>(s.frame.back() - s.frame.front() + 1);
  if (grid > 20 * s.value.size())
    throw std::invalid_argument("signal: " + std::to_string(s.value.size()) + " valid samples spread over " +
                                std::to_string(grid) + " frames: too sparse to identify");
  y->assign(grid, 0.0);
  valid->assign(grid, 0);
  for (size_t i = 0; i < s.value.size(); ++i) {
    const size_t k = static_cast<size_t>(s.frame[i] - s.frame.front());
    (*y)[k] = s.value[i];
    (*valid)[k] = 1;
  }
  g->spectrum_first_frame = s.frame.front();
  g->spectrum_samples = s.value.size();
  g->method = "nothing filled: the spectrum (start values only) is the DFT of the valid samples at their frame "
              "times (missing frames contribute nothing); " + fit_words(L);
}

/// Whether a fitted mode is finite, below Nyquist and still within two main lobes of the spectral
/// peak it started from (a start that ran to another mode, as a harmonic's may to the fundamental
/// of a nonlinear decay whose frequency drifts, is not).
bool stayed(const FittedMode& m, const SpectralPeak& peak, double lobe_hz, double sample_rate_hz) {
  return std::isfinite(m.f_hz) && std::isfinite(m.f_std_hz) && std::isfinite(m.zeta) && std::isfinite(m.zeta_std) &&
         m.f_hz > 0 && m.f_hz < 0.5 * sample_rate_hz && std::abs(m.f_damped_hz - peak.f_hz) < 2 * lobe_hz;
}

/// Each fitted mode's values at the samples (*per_mode) and the signal minus the line and all modes (*rest).
void split_modes(const Signal& s, const SignalLayout& L, const DampedSinusoidFit& fit,
                 std::vector<std::vector<double>>* per_mode, std::vector<double>* rest) {
  per_mode->resize(fit.modes.size());
  rest->resize(s.value.size());
  for (size_t i = 0; i < rest->size(); ++i)
    (*rest)[i] = s.value[i] - (fit.offset + fit.slope_per_s * (s.t_s[i] - fit.t_ref_s));
  for (size_t k = 0; k < fit.modes.size(); ++k) {
    fit.mode_values(s, L.step_s, static_cast<int>(k), &(*per_mode)[k]);
    for (size_t i = 0; i < rest->size(); ++i) (*rest)[i] -= (*per_mode)[k][i];
  }
}

/// One mode's report: the fit, its spectral peak, and the decrement from the half-cycle peaks of *y
/// (the mode's values, to which the residual noise is added here).
ModeReport mode_report(const Signal& s, const SignalLayout& L, const FittedMode& fm, const SpectralPeak& peak,
                       double noise_std, double min_samples_per_period, const std::vector<double>& rest,
                       std::vector<double>* yp) {
  ModeReport mr;
  mr.fit = fm;
  mr.spectral_f_hz = peak.f_hz;
  mr.spectral_peak_db = peak.floor_ratio_db;
  const double per_period = 1.0 / (L.step_s * fm.f_damped_hz);
  if (per_period < min_samples_per_period) {
    mr.no_decrement_reason = fmt(per_period, 3) + " samples per period (the peak heights need at least " +
                             fmt(min_samples_per_period, 2) + ")";
    return mr;
  }
  std::vector<double>& y = *yp;
  for (size_t i = 0; i < y.size(); ++i) y[i] += rest[i];  // this mode plus the residual noise
  // Crossings with a 3-sigma hysteresis; only peaks above 10 sigma enter the decrement (below, the
  // noise lifts |A| on average and flattens the decay).
  std::vector<Peak> pk = find_half_cycle_peaks(s, L, y, mr.fit.f_damped_hz, 3.0 * noise_std);
  pk.erase(std::remove_if(pk.begin(), pk.end(), [&](const Peak& p) { return std::abs(p.value) < 10.0 * noise_std; }),
           pk.end());
  mr.decrement_peaks = static_cast<int>(pk.size());
  mr.no_decrement_reason = std::to_string(pk.size()) +
                           " clean half-cycle peaks (at least 4 in one gap-free stretch, 10 noise std high, are needed)";
  if (pk.size() >= 4) {
    try {
      mr.decrement = log_decrement_from_peaks(pk, mr.fit.f_damped_hz, mr.fit.omega_rad_s);
      mr.has_decrement = true;
      mr.no_decrement_reason.clear();
    } catch (const std::invalid_argument& e) {
      mr.no_decrement_reason = e.what();
    }
  }
  return mr;
}

Warning mode_warning(const char* code, Severity severity, size_t k, const std::string& text) {
  return {code, severity, text, "modes[" + std::to_string(k) + "]"};
}

/// A mode within 0.5 % of an integer multiple (>= 2) of mode 1 is marked as a possible harmonic.
void warn_harmonics(Identification* R) {
  const ModeReport& m1 = R->modes.front();
  for (size_t k = 1; k < R->modes.size(); ++k) {
    ModeReport& m = R->modes[k];
    const double ratio = m.fit.f_hz / m1.fit.f_hz, n = std::round(ratio);
    if (n < 2 || std::abs(ratio - n) >= 0.005 * n) continue;
    m.possible_harmonic = true;
    m.harmonic_order = static_cast<int>(n);
    R->warnings.push_back(mode_warning("harmonic", Severity::kWarning, k,
                                       "the peak at " + fmt(m.fit.f_hz) + " Hz is within 0.5 % of " + fmt(n, 2) +
                                           " x f1: possibly a harmonic of a nonlinear oscillation, not a mode"));
  }
}

/// Damping and frequency that change between the largest and the smallest amplitude band by more
/// than 3 standard errors (and 10 % of zeta, 0.1 % of f).
void warn_amplitude_dependence(const ModeReport& m1, Identification* R) {
  if (!m1.has_decrement || m1.decrement.bands.size() < 2) return;
  const AmplitudeBand &lo = m1.decrement.bands.front(), &hi = m1.decrement.bands.back();
  const double dz = hi.zeta - lo.zeta, sz = std::hypot(hi.zeta_std, lo.zeta_std);
  if (std::abs(dz) > 3 * sz && std::abs(dz) > 0.1 * std::abs(lo.zeta))
    R->warnings.push_back(mode_warning(
        "amplitude_dependent_damping", Severity::kWarning, 0,
        "amplitude-dependent damping: mode 1 zeta is " + fmt(hi.zeta) + " +- " + fmt(hi.zeta_std, 2) +
            " at amplitudes " + fmt(hi.amplitude_min) + "-" + fmt(hi.amplitude_max) + " and " + fmt(lo.zeta) +
            " +- " + fmt(lo.zeta_std, 2) + " at " + fmt(lo.amplitude_min) + "-" + fmt(lo.amplitude_max) +
            ": one damping ratio (or one Rayleigh alpha) is an average over this decay"));
  const double df = hi.f_hz - lo.f_hz, sf = std::hypot(hi.f_std_hz, lo.f_std_hz);
  if (lo.f_hz > 0 && hi.f_hz > 0 && std::abs(df) > 3 * sf && std::abs(df) > 1e-3 * lo.f_hz)
    R->warnings.push_back(mode_warning("amplitude_dependent_frequency", Severity::kWarning, 0,
                                       "amplitude-dependent frequency: mode 1 has " + fmt(hi.f_hz, 6) +
                                           " Hz at large and " + fmt(lo.f_hz, 6) + " Hz at small amplitude"));
}

/// Per mode: no peak decrement, and damping that is negative beyond 3 standard errors.
void warn_mode_damping(Identification* R) {
  for (size_t k = 0; k < R->modes.size(); ++k) {
    const ModeReport& m = R->modes[k];
    if (!m.has_decrement && !m.possible_harmonic)
      R->warnings.push_back(mode_warning(
          "no_peak_decrement", Severity::kWarning, k,
          "no peak decrement for the mode at " + fmt(m.fit.f_hz) + " Hz: " + m.no_decrement_reason + "; the record has " +
              std::to_string(R->gaps.segments) + " gap-free segment(s); its zeta is the damped-sinusoid fit's only"));
    if (m.fit.zeta + 3.0 * m.fit.zeta_std < 0.0)
      R->warnings.push_back(mode_warning("negative_damping", Severity::kUntrusted, k,
                                         "the mode at " + fmt(m.fit.f_hz) + " Hz grows (zeta " + fmt(m.fit.zeta) +
                                             " +- " + fmt(m.fit.zeta_std, 2) +
                                             "): not a free decay (forcing, or the window starts before release)"));
  }
}

/// Warnings about harmonics, a large first-mode amplitude, amplitude-dependent damping or
/// frequency, missing decrements and negative damping.
void add_warnings(const IdentifyOptions& o, Identification* out) {
  Identification& R = *out;
  if (R.modes.empty()) return;
  warn_harmonics(&R);
  const ModeReport& m1 = R.modes.front();
  if (o.reference_length_m > 0 && m1.fit.amplitude > o.large_amplitude_fraction * o.reference_length_m)
    R.warnings.push_back(mode_warning(
        "large_amplitude", Severity::kWarning, 0,
        "large amplitude: mode 1 starts at " + fmt(m1.fit.amplitude) + " (" +
            fmt(100 * m1.fit.amplitude / o.reference_length_m, 3) +
            " % of the length): every linear estimate (frequency, damping, E) is biased there; "
            "fit the nonlinear model instead (flexid fit)"));
  warn_amplitude_dependence(m1, &R);
  warn_mode_damping(&R);
}

}  // namespace

Identification Identifier::identify(const Signal& s) {
  const SignalLayout L = analyse_layout(s);
  if (s.value.size() < 16) throw std::invalid_argument("signal: at least 16 samples are needed, got " + std::to_string(s.value.size()));
  Identification R = describe_signal(s, L);
  const Segment longest = L.segments[L.longest_segment()];
  // The spectrum gives start values only. From the longest gap-free segment when it holds at least
  // half the samples; otherwise the DFT of the valid samples on the whole frame grid.
  std::vector<StartPeak> peaks;
  if (2 * longest.count >= s.value.size()) {
    segment_gaps(s, L, longest, &R.gaps);
    peaks = spectral_peaks(s.value.data() + longest.first, nullptr, longest.count, L.step_s, &R.spectrum_bin_hz);
  } else {
    std::vector<double> y;
    std::vector<unsigned char> valid;
    frame_grid(s, L, &y, &valid, &R.gaps);
    peaks = spectral_peaks(y.data(), valid.data(), y.size(), L.step_s, &R.spectrum_bin_hz);
  }
  if (peaks.empty())
    throw std::invalid_argument("signal: no oscillation of at least two cycles stands " +
                                fmt(options_.spectrum.peak_to_floor_db) + " dB above the noise floor");

  // Fit all peaks jointly; drop the starts whose modes ran away and refit, then the modes below
  // min_amplitude_snr standard errors and refit.
  DampedSinusoidFit fit;
  for (int pass = 0; pass < 4; ++pass) {
    std::vector<DampedSinusoidStart> start;
    for (const StartPeak& p : peaks) start.push_back({p.peak.f_hz, -1.0});
    if (!fit_workspace_) fit_workspace_ = std::make_unique<DampedSinusoidWorkspace>();
    fit = fit_damped_sinusoids(s, L, start, options_.fit, fit_workspace_.get());
    std::vector<StartPeak> kept, strong;
    for (const FittedMode& m : fit.modes) {
      const StartPeak& p = peaks[static_cast<size_t>(m.start_index)];
      if (!stayed(m, p.peak, p.lobe_hz, R.sample_rate_hz)) continue;
      kept.push_back(p);
      if (m.amplitude > options_.min_amplitude_snr * m.amplitude_std) strong.push_back(p);
    }
    if (kept.size() == peaks.size()) kept = strong;  // none ran away: the weak ones go
    if (kept.size() == peaks.size()) break;
    if (kept.empty() || pass == 3)
      throw std::invalid_argument("signal: the damped-sinusoid fit found no significant mode");
    peaks = kept;
  }
  // The fitted modes are sorted by frequency; their peaks in the same order.
  std::vector<StartPeak> sorted;
  for (const FittedMode& m : fit.modes) sorted.push_back(peaks[static_cast<size_t>(m.start_index)]);
  peaks = sorted;
  R.fit = fit;
  if (!fit.converged)
    R.warnings.push_back({"not_converged", Severity::kUntrusted,
                          "the damped-sinusoid fit did not converge in " + std::to_string(fit.iterations) +
                              " iterations",
                          ""});

  // Per mode: the signal with the line and the other modes removed, its half-cycle peaks, decrement.
  split_modes(s, L, fit, &work_modes_, &work_rest_);  // reused between calls: no fresh pages
  for (size_t k = 0; k < fit.modes.size(); ++k)
    R.modes.push_back(mode_report(s, L, fit.modes[k], peaks[k].peak, fit.noise_std,
                                options_.min_samples_per_period_for_decrement, work_rest_, &work_modes_[k]));
  add_warnings(options_, &R);
  return R;
}

}  // namespace flexid::identify
