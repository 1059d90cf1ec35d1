// Paper Fig. 12: the detrended signal, its peaks and the envelope A1 exp(-sigma1 (t - t1)) with
// identify's first-mode decay rate. Peaks: identify.json's when it lists them, else identify's
// half-cycle peak finder on the signal here.
#include <algorithm>
#include <cmath>

#include "flexid/identify/log_decrement.h"
#include "report/figures.h"
#include "report/report_warnings.h"
#include "report/vega_spec.h"

namespace flexid::app::report {

using json = nlohmann::json;

namespace {

// The noise std of y from its second differences inside gap-free runs (robust: the median of
// |d2| / 0.6745 is the std of d2, which is sqrt(6) times the samples' for white noise).
double noise_from_second_differences(const identify::Signal& s, const std::vector<double>& y) {
  std::vector<double> d2;
  for (size_t i = 1; i + 1 < y.size(); ++i)
    if (s.frame[i] == s.frame[i - 1] + 1 && s.frame[i + 1] == s.frame[i] + 1)
      d2.push_back(std::abs(y[i + 1] - 2 * y[i] + y[i - 1]));
  if (d2.empty()) return 0.0;
  std::nth_element(d2.begin(), d2.begin() + static_cast<long>(d2.size() / 2), d2.end());
  return d2[d2.size() / 2] / 0.6745 / std::sqrt(6.0);
}

// The upper half-cycle extrema of the detrended signal y (crossings with a 3-noise-std hysteresis).
std::vector<Mode::Peak> upper_peaks(const ReportData& d, const std::vector<double>& y) {
  std::vector<Mode::Peak> out;
  const identify::Signal s{d.signal.t_s, y, d.signal.frame};
  try {
    const identify::SignalLayout layout = identify::analyse_layout(s);
    double noise = d.id.is_object() && d.id.contains("fit") ? json_number(d.id["fit"], "noise_std") : kNaN;
    if (!std::isfinite(noise)) noise = noise_from_second_differences(s, y);
    for (const identify::Peak& p : identify::find_half_cycle_peaks(s, layout, y, d.f1, 3.0 * noise))
      if (p.value > 0) out.push_back({p.t_s, p.value});
  } catch (const std::invalid_argument&) {
  }
  return out;
}

json decay_spec(const std::string& signal_name, const std::string& unit, const json& srows, const json& prow, const json& erow) {
  json spec = base_spec(860, 300);
  json layers = json::array();
  layers.push_back({{"data", {{"values", srows}}},
                    {"mark", {{"type", "line"}, {"strokeWidth", 0.8}, {"color", "#9ab"}}},
                    {"params", zoom_param()},
                    {"encoding", {{"x", quantitative("t", "t [s]")}, {"y", quantitative("v", signal_name + " - mean [" + unit + "]")}}}});
  layers.push_back({{"data", {{"values", prow}}},
                    {"mark", {{"type", "point"}, {"filled", true}, {"color", "#1f77b4"}, {"size", 30}}},
                    {"encoding",
                     {{"x", quantitative("t")},
                      {"y", quantitative("v")},
                      {"tooltip", {{{"field", "t"}, {"format", ".4f"}}, {{"field", "v"}, {"format", ".4f"}}}}}}});
  if (!erow.empty())
    layers.push_back({{"data", {{"values", erow}}},
                      {"mark", {{"type", "line"}, {"color", "#d62728"}, {"strokeDash", {6, 3}}}},
                      {"encoding",
                       {{"x", quantitative("t")},
                        {"y", quantitative("v")},
                        {"detail", {{"field", "side"}, {"type", "nominal"}}}}}});
  spec["layer"] = layers;
  return spec;
}

}  // namespace

void add_decay_figure(const ReportData& d, FigureSet* out) {
  const Samples& sig = d.signal;
  if (sig.t_s.empty() || !std::isfinite(d.f1)) {
    out->notes.push_back("Fig. 12 (decay): needs a track and identify's first mode");
    return;
  }
  double mean = 0;
  for (double v : sig.value) mean += v;
  mean /= sig.value.size();
  std::vector<double> y;
  for (double v : sig.value) y.push_back(v - mean);
  std::vector<Mode::Peak> peaks = d.modes[0].peaks;
  const bool own = peaks.empty();
  if (own) peaks = upper_peaks(d, y);
  if (peaks.empty()) {
    out->notes.push_back("Fig. 12 (decay): no peaks in " + d.signal_name);
    return;
  }
  double sigma = d.modes[0].sigma;
  if (!std::isfinite(sigma) && std::isfinite(d.modes[0].delta)) sigma = d.modes[0].delta * d.f1;

  const double scale = d.unit.scale;
  json srows = json::array(), prow = json::array(), erow = json::array();
  for (size_t i : decimate(sig.t_s.size(), 3000)) srows.push_back({{"t", sig.t_s[i]}, {"v", scale * y[i]}});
  for (const Mode::Peak& p : peaks) prow.push_back({{"t", p.t_s}, {"v", scale * p.amplitude}});
  std::vector<double> et, ea;
  if (std::isfinite(sigma)) {
    const double t1 = peaks.front().t_s, a1 = peaks.front().amplitude;
    for (int k = 0; k <= 200; ++k) {
      const double t = sig.t_s.front() + (sig.t_s.back() - sig.t_s.front()) * k / 200.0;
      const double e = scale * a1 * std::exp(-sigma * (t - t1));
      erow.push_back({{"t", t}, {"v", e}, {"side", "+"}});
      erow.push_back({{"t", t}, {"v", -e}, {"side", "-"}});
      et.push_back(t);
      ea.push_back(e);
    }
  }
  out->figures.push_back({"fig-decay", "Decay envelope and logarithmic decrement (paper Fig. 12)",
                          "The detrended " + d.signal_name + ", its peaks" +
                              std::string(own ? " (half-cycle extrema, found here)" : " (from identify)") +
                              " and the envelope A1 exp(-zeta1 omega1 (t - t1)) with identify's first-mode damping.",
                          "fig12_decay.png", decay_spec(d.signal_name, d.unit.name, srows, prow, erow)});
  out->figures.back().warnings = warnings_with_code(d, "amplitude_dependent_damping");

  std::vector<double> sm, pt, pa;
  for (double v : y) sm.push_back(scale * v);
  for (const Mode::Peak& p : peaks) {
    pt.push_back(p.t_s);
    pa.push_back(scale * p.amplitude);
  }
  out->gnuplot.write_data("fig12_signal.dat", {sig.t_s, sm});
  out->gnuplot.write_data("fig12_peaks.dat", {pt, pa});
  out->gnuplot.write_data("fig12_envelope.dat", {et, ea});
  out->gnuplot.plot(
      "fig12_decay.png",
      "set title 'Decay envelope (logarithmic decrement)'\nset xlabel 't [s]'\nset ylabel '" + d.signal_name +
          " - mean [" + d.unit.name + "]'\nplot 'fig12_signal.dat' u 1:2 w l lc rgb '#99aabb' t 'signal', 'fig12_peaks.dat' u 1:2 w p "
          "pt 7 ps 0.6 lc rgb '#1f77b4' t 'peaks'" +
          (et.empty() ? std::string()
                      : ", 'fig12_envelope.dat' u 1:2 w l dt 2 lc rgb '#d62728' t 'envelope', '' u 1:(-$2) w l dt 2 lc "
                        "rgb '#d62728' notitle") +
          "\n");
}

}  // namespace flexid::app::report
