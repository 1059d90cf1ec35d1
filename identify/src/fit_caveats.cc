// After the fit: what identify sees in the measured motion that the fitted model cannot represent.
// Rayleigh damping is linear: when the measured decay's damping depends on its amplitude (dry
// friction in the clamp, air drag), the fitted alpha is an average over the record.
#include <algorithm>
#include <cmath>

#include "fit_stages.h"
#include "flexid/identify/modal_identification.h"

namespace flexid::identify::detail {

namespace {

// The measured coordinate c as a Signal on the frame clock (frames from the median time step).
Signal measured_signal(const MeasuredPath& track, const Observation& obs, int c) {
  std::vector<double> dt;
  for (size_t k = 1; k < track.size(); ++k) dt.push_back(track.t_s[k] - track.t_s[k - 1]);
  std::nth_element(dt.begin(), dt.begin() + static_cast<long>(dt.size() / 2), dt.end());
  const double step = dt[dt.size() / 2];
  Signal s;
  long last = -1;
  for (size_t k = 0; k < track.size(); ++k) {
    const long frame = std::lround((track.t_s[k] - track.t_s[0]) / step);
    if (frame <= last) continue;
    last = frame;
    s.t_s.push_back(track.t_s[k]);
    s.frame.push_back(frame);
    s.value.push_back(obs.measured(track, k)[c]);
  }
  return s;
}

}  // namespace

void add_damping_caveat(const MeasuredPath& track, const Observation& obs, FitSummary* s) {
  if (track.size() < 16) return;
  const int c = estimation_window(track, obs).coordinate;
  Identification id;
  try {
    Identifier identifier;
    id = identifier.identify(measured_signal(track, obs, c));
  } catch (const std::exception&) {
    return;  // nothing identify can say about this motion
  }
  for (const Warning& w : id.warnings)
    if (w.code == "amplitude_dependent_damping")
      s->warnings.push_back({w.code, Severity::kWarning,
                             "alpha is an average over this decay: the measured damping depends on the amplitude (" +
                                 w.text.substr(w.text.find(':') + 2) + ")",
                             "alpha_per_s"});
}

}  // namespace flexid::identify::detail
