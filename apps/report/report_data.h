// What the stages left, read once into one value that every figure and table of the report draws
// from: the track, identify's modes, the fit, and the marker's path measured and fitted.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "report/numeric_csv.h"
#include "report/report.h"
#include "track_csv.h"

namespace flexid::app::report {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One window or band of the decay: its amplitude [signal's unit] and damping ratio.
struct AmplitudeDamping {
  double t_s = kNaN;  ///< the window's centre (NaN for a band)
  double amplitude = kNaN, zeta = kNaN, zeta_std = kNaN;
  double amplitude_min = kNaN, amplitude_max = kNaN;  ///< a band's edges (NaN for a window)
};

/// A mode as identify.json gives it; NaN where a key is absent.
struct Mode {
  double f = kNaN, f_std = kNaN, zeta = kNaN, zeta_std = kNaN;
  double sigma = kNaN;  ///< decay rate [1/s]: decay_rate_per_s, else zeta 2 pi f
  double delta = kNaN;  ///< log_decrement
  struct Peak {
    double t_s, amplitude;
  };
  std::vector<Peak> peaks;  ///< the decay's peaks when identify.json lists them (`peaks`)
  int harmonic_order = 0;   ///< N > 0: a peak at N x f1 (`harmonic_order`), a harmonic, not a mode
  bool possible_harmonic = false;  ///< identify's flag: near an integer multiple of f1
  int number = 0;           ///< the true mode's number (1, 2, ...: harmonics skipped); 0 for a harmonic
  /// Damping against amplitude: peak_decrement.sliding_windows, else its amplitude_bands.
  std::vector<AmplitudeDamping> damping;
  std::string damping_source;  ///< "sliding windows of 4 cycles", "amplitude bands"; empty: none
  bool harmonic() const { return harmonic_order > 0; }
};

/// A warning of identify or the fit: what it says and the number it concerns.
struct Warning {
  std::string stage;     ///< "identify" or "fit"
  std::string code;      ///< e.g. "harmonic", "amplitude_dependent_damping"; empty for a plain string
  std::string severity;  ///< "warning" or "untrusted"
  std::string text;
  /// The key of the number it is about: "youngs_modulus_pa", "alpha_per_s", "beta_s",
  /// "time_shift_s", "modes[K]", "rayleigh", or "" (the result as a whole).
  std::string concerns;
};

/// A result's `trusted` and `untrusted_reason` (trusted when the key is absent).
struct Trust {
  bool trusted = true;
  std::string reason;
};

/// The unit identify's signal is shown in: metres as mm, pixels as px.
struct SignalUnit {
  std::string name = "mm";  ///< "mm", "px", or "" (unknown)
  double scale = 1e3;       ///< shown = scale * value in the file
};
SignalUnit signal_unit(const std::string& signal_name);

/// The track's frames: how many, how many found, their quality and rate.
struct TrackStats {
  long frames = 0, found = 0;
  double quality_sum = 0.0;
  double fps = kNaN;
};

/// The marker in the world frame [m]: from the fit's trace (measured and fitted) or, without one,
/// the track's valid frames (measured only). One entry per row, NaN where a value is absent (a lost
/// frame, a track without z, no fit).
struct TipPath {
  std::vector<double> t, x, y, z, x_fit, y_fit, z_fit;
  bool fitted = false;  ///< from the trace
  bool has_z() const;      ///< a measured z somewhere
  bool has_z_fit() const;  ///< a fitted z somewhere
  size_t size() const { return t.size(); }
};

/// The marker in footage pixels, measured and fitted (the trace's u_px,v_px,u_fit_px,v_fit_px when
/// the fit compared pixels through a perspective camera); empty otherwise.
struct PixelPath {
  std::vector<double> t, u, v, u_fit, v_fit;
  size_t size() const { return t.size(); }
};

/// One free decay identify found (identify.json `segments[]`, identify/free_decays.h), in the
/// track's time: its span and what began it (`record start`, `release`, `after an event`) and ended it
/// (`record end`, `noise floor`, `another event`).
struct Segment {
  double start_s = kNaN, end_s = kNaN;
  std::string start, end;
  bool headline = false;  ///< the one identify's result is of
};

struct ReportData {
  std::vector<StageStatus> stages;  ///< the input's, with the stage files' problems added
  std::vector<std::string> notes;   ///< what could not be read besides a stage (the trace)
  std::optional<TrackTable> track;
  nlohmann::json id, fit;  ///< identify.json, fit.json; null when absent or unreadable
  std::string signal_name = "y_m";  ///< identify's signal (without identify: y_m, else v_px)
  SignalUnit unit;                  ///< its unit on the page
  Samples signal;                   ///< its valid samples in the track
  std::vector<Warning> warnings;    ///< identify's, then the fit's
  Trust id_trust, fit_trust;
  TrackStats stats;
  std::vector<Mode> modes;
  double f1 = kNaN;  ///< the first mode's frequency [Hz]
  TipPath path;
  PixelPath pixels;
  std::vector<Segment> segments;  ///< identify.json's `segments[]` (valid entries, in its order)
  bool plate = false;  ///< fit.json says "model": "plate" (or 3 dimensions), or the trace has z_fit_m
};

/// Reads every stage file the input names. Never throws: a file that cannot be read is its stage's
/// failure (or, for the trace, a note).
ReportData read_report_data(const ReportInput& input);

/// The warnings in a result's `warnings` (strings: severity warning, concerning the whole result).
std::vector<Warning> read_warnings(const nlohmann::json& result, const std::string& stage);
/// The result's `trusted` / `untrusted_reason`.
Trust read_trust(const nlohmann::json& result);

/// j[key] when it is a number, else NaN.
double json_number(const nlohmann::json& j, const std::string& key);

}  // namespace flexid::app::report
