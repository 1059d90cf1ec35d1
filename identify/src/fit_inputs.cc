// Stage 1 of the fit: the checks of its inputs, and the window its estimates run on.
#include <cmath>
#include <stdexcept>

#include "fit_stages.h"
#include "flexid/identify/fit_estimates.h"

namespace flexid::identify::detail {

void check_fit_inputs(const MeasuredPath& track, const FitOptions& options, const Observation& obs, const Layout& L,
                      int structure_dims, bool has_tip_body, const std::string& structure) {
  options.validate();
  if (options.fit_tip_mass && !has_tip_body)
    throw std::invalid_argument("fit: fit_tip_mass needs a tip body in the experiment");
  if (!track.z_m.empty() && track.z_m.size() != track.size())
    throw std::invalid_argument("fit: the track's t_s and z_m differ in length");
  if (!track.z_m.empty() && structure_dims < 3 && obs.name() == "world")
    throw std::invalid_argument("fit: the track has z_m but the " + structure +
                                " moves in the x-y plane (leave z_m empty)");
  obs.check(track);
  const int d = obs.dimensions();
  for (size_t k = 0; k < track.size(); ++k) {
    const Eigen::Vector3d m = obs.measured(track, k);
    bool finite = std::isfinite(track.t_s[k]);
    for (int c = 0; c < d; ++c) finite = finite && std::isfinite(m[c]);
    if (!finite)
      throw std::invalid_argument("fit: sample " + std::to_string(k) + " of the track is not finite");
  }
  for (size_t k = 1; k < track.size(); ++k)
    if (!(track.t_s[k] > track.t_s[k - 1])) throw std::invalid_argument("fit: the track's times must increase");
  if (d * static_cast<int>(track.size()) <= L.n)
    throw std::invalid_argument("fit: the track has " + std::to_string(track.size()) + " samples, too few for " +
                                std::to_string(L.n) + " unknowns");
}

std::vector<double> continuation_windows(const MeasuredPath& track, double window_s) {
  const double span = track.size() > 1 ? track.t_s.back() - track.t_s.front() : 0.0;
  std::vector<double> out;
  if (!(window_s > 0.0) || span <= 1.5 * window_s) return out;
  for (double w = window_s; w < span / 1.5; w *= 2.0) out.push_back(w);
  return out;
}

void unknown_bounds(const Layout& L, const FitOptions& o, Eigen::VectorXd* lower, Eigen::VectorXd* upper) {
  lower->resize(L.n);
  upper->resize(L.n);
  for (FitUnknown u : L.unknowns) {
    (*lower)[L.at(u)] = fit_unknown_info(u).lower(o);
    (*upper)[L.at(u)] = fit_unknown_info(u).upper(o);
  }
}

MeasuredPath samples_until(const MeasuredPath& track, double t_end) {
  MeasuredPath p;
  auto keep = [&](const std::vector<double>& from, std::vector<double>& to, size_t k) {
    if (from.size() == track.size()) to.push_back(from[k]);
  };
  for (size_t k = 0; k < track.size() && track.t_s[k] <= t_end; ++k) {
    p.t_s.push_back(track.t_s[k]);
    keep(track.x_m, p.x_m, k);
    keep(track.y_m, p.y_m, k);
    keep(track.z_m, p.z_m, k);
    keep(track.u_px, p.u_px, k);
    keep(track.v_px, p.v_px, k);
  }
  return p;
}

EstimationWindow estimation_window(const MeasuredPath& track, const Observation& obs) {
  EstimationWindow w;
  const int d = obs.dimensions();
  // The estimates follow the coordinate that moves most (the second unless the first moves more; the
  // third when it moves most).
  double var[3] = {0, 0, 0}, mean[3] = {0, 0, 0};
  const double n = static_cast<double>(track.size());
  for (size_t k = 0; k < track.size(); ++k) {
    const Eigen::Vector3d m = obs.measured(track, k);
    for (int c = 0; c < d; ++c) mean[c] += m[c] / n;
  }
  for (size_t k = 0; k < track.size(); ++k) {
    const Eigen::Vector3d m = obs.measured(track, k);
    for (int c = 0; c < d; ++c) var[c] += (m[c] - mean[c]) * (m[c] - mean[c]);
  }
  w.coordinate = var[1] >= var[0] ? 1 : 0;
  if (d == 3 && var[2] > var[w.coordinate]) w.coordinate = 2;
  std::vector<double> v(track.size());
  for (size_t k = 0; k < track.size(); ++k) v[k] = obs.measured(track, k)[w.coordinate];
  w.period_s = mean_crossing_period(track.t_s, v);
  // The estimates run on the first 4.5 periods of the track (or all of it): shorter simulations, and
  // the least squares only needs a start inside its basin.
  w.head_end_s = w.period_s > 0.0 ? track.t_s.front() + 4.5 * w.period_s : track.t_s.back();
  size_t head = 0;
  while (head < track.size() && track.t_s[head] <= w.head_end_s) ++head;
  w.on_head = head >= 8 && head + track.size() / 5 < track.size();
  // The head must oscillate itself (a record that starts at rest, before the release, does not).
  if (w.on_head) {
    const std::vector<double> t_head(track.t_s.begin(), track.t_s.begin() + static_cast<long>(head));
    const std::vector<double> v_head(v.begin(), v.begin() + static_cast<long>(head));
    const double p = mean_crossing_period(t_head, v_head);
    if (!(p > 0.0) || std::abs(std::log(p / w.period_s)) > 0.25) {
      w.on_head = false;
      w.note = "the first 4.5 periods do not oscillate with the track's period (a start at rest?): the estimates "
               "use the whole track";
    }
  }
  if (!w.on_head) w.head_end_s = track.t_s.back();
  return w;
}

}  // namespace flexid::identify::detail
