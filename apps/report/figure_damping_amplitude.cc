// The first mode's damping ratio against amplitude over the free decay: identify's sliding windows
// (peak_decrement.sliding_windows), else its amplitude bands, each zeta with +- one standard error.
// A damping that changes with amplitude is not Rayleigh damping (a constant alpha, beta).
#include <cmath>
#include <sstream>

#include "report/figures.h"
#include "report/html_text.h"
#include "report/report_warnings.h"
#include "report/vega_spec.h"

namespace flexid::app::report {

using json = nlohmann::json;

namespace {

json damping_spec(const json& rows, const std::string& unit) {
  json spec = base_spec(700, 300);
  json x = quantitative("amplitude", "amplitude [" + unit + "]");
  x["scale"] = {{"zero", false}, {"padding", 24}};
  json y = quantitative("zeta", "damping ratio zeta1");
  y["scale"] = {{"zero", false}, {"padding", 24}};
  const json tooltip = {{{"field", "amplitude"}, {"format", ".4g"}}, {{"field", "zeta"}, {"format", ".4g"}},
                        {{"field", "zeta_std"}, {"format", ".2g"}}};
  spec["data"] = {{"values", rows}};
  spec["layer"] = json::array(
      {{{"mark", {{"type", "rule"}, {"color", "#1f77b4"}}},
        {"encoding", {{"x", quantitative("amplitude")}, {"y", quantitative("zeta_lo")}, {"y2", {{"field", "zeta_hi"}}}}}},
       {{"mark", {{"type", "point"}, {"filled", true}, {"color", "#1f77b4"}, {"size", 40}}},
        {"params", zoom_param()},
        {"encoding", {{"x", x}, {"y", y}, {"tooltip", tooltip}}}}});
  return spec;
}

}  // namespace

void add_damping_amplitude_figure(const ReportData& d, FigureSet* out) {
  if (d.modes.empty() || d.modes[0].damping.empty()) return;  // identify gave none: nothing to say
  const Mode& m = d.modes[0];
  const SignalUnit& unit = d.unit;
  json rows = json::array();
  std::vector<double> a, z, zs;
  for (const AmplitudeDamping& w : m.damping) {
    const double s = std::isfinite(w.zeta_std) ? w.zeta_std : 0.0;
    rows.push_back({{"amplitude", unit.scale * w.amplitude}, {"zeta", w.zeta}, {"zeta_std", finite_or_null(w.zeta_std)},
                    {"zeta_lo", w.zeta - s}, {"zeta_hi", w.zeta + s}, {"t_s", finite_or_null(w.t_s)}});
    a.push_back(unit.scale * w.amplitude);
    z.push_back(w.zeta);
    zs.push_back(s);
  }
  out->figures.push_back({"fig-damping-amplitude", "Damping against amplitude (first mode)",
                          "The first mode's damping ratio zeta1 in " + m.damping_source + " of the free decay of " +
                              d.signal_name + " against the amplitude there [" + unit.name +
                              "], with +- one standard error (identify's peak decrement). Rayleigh damping is the "
                              "same at every amplitude.",
                          "fig_damping_amplitude.png", damping_spec(rows, unit.name)});
  out->figures.back().warnings = warnings_with_code(d, "amplitude_dependent_damping");
  out->gnuplot.write_data("fig_damping_amplitude.dat", {a, z, zs});
  out->gnuplot.plot("fig_damping_amplitude.png",
                    "set title 'Damping against amplitude (first mode)'\nset xlabel 'amplitude [" + unit.name +
                        "]'\nset ylabel 'damping ratio zeta1'\nset offsets graph 0.06, graph 0.06, graph 0.1, graph 0.1\nplot 'fig_damping_amplitude.dat' u 1:2:3 w yerrorbars "
                        "pt 7 lc rgb '#1f77b4' t '" + m.damping_source + "'\n",
                    900, 560);
}

}  // namespace flexid::app::report
