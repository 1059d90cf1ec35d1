// Paper Figs. 3, 13: the amplitude spectrum of identify's signal (identify's SpectrumAnalyzer on
// the frame grid, lost frames left out) with the modes identify found.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "flexid/identify/spectrum.h"
#include "report/figures.h"
#include "report/html_text.h"
#include "report/report_warnings.h"
#include "report/vega_spec.h"

namespace flexid::app::report {

using json = nlohmann::json;

namespace {

/// Frequency [Hz] and amplitude [signal's unit] from bin 1 to Nyquist; empty below 8 valid samples.
void amplitude_spectrum(const Samples& s, std::vector<double>* f, std::vector<double>* a) {
  if (s.t_s.size() < 8) return;
  const long frames = s.frame.back() - s.frame.front();
  if (frames < 7 || !(s.t_s.back() > s.t_s.front())) return;
  const double step = (s.t_s.back() - s.t_s.front()) / static_cast<double>(frames);
  const size_t n = static_cast<size_t>(frames) + 1;
  std::vector<double> y(n, 0.0);
  std::vector<unsigned char> valid(n, 0);
  for (size_t i = 0; i < s.frame.size(); ++i) {
    const size_t k = static_cast<size_t>(s.frame[i] - s.frame.front());
    y[k] = s.value[i];
    valid[k] = 1;
  }
  try {
    identify::SpectrumAnalyzer analyzer(n, 2);
    analyzer.peaks(y.data(), valid.data(), n, step, identify::SpectrumOptions{});
    const std::vector<double>& mag = analyzer.magnitude();
    // The analyser's magnitude is half a sinusoid's amplitude (its window sum normalisation).
    for (size_t k = 1; k < mag.size(); ++k) {
      f->push_back(static_cast<double>(k) * analyzer.bin_hz());
      a->push_back(2.0 * mag[k]);
    }
  } catch (const std::exception&) {
    f->clear();
    a->clear();
  }
}

json spectrum_spec(const std::vector<double>& f, const std::vector<double>& a, const json& marks, double fmax_show,
                   const SignalUnit& unit) {
  json rows = json::array();
  for (size_t i : decimate(f.size(), 3000)) rows.push_back({{"f", f[i]}, {"amp", std::max(unit.scale * a[i], 1e-9)}});
  json spec = base_spec(860, 320);
  json x = quantitative("f", "frequency [Hz]");
  x["scale"] = {{"domain", {0, fmax_show}}};
  json y = quantitative("amp", "amplitude [" + unit.name + "]");
  y["scale"] = {{"type", "log"}};
  json line = {{"data", {{"values", rows}}},
               {"mark", {{"type", "line"}, {"strokeWidth", 1.2}, {"color", "#1f77b4"}, {"clip", true}}},
               {"params", zoom_param()},
               {"encoding",
                {{"x", x},
                 {"y", y},
                 {"tooltip", {{{"field", "f"}, {"format", ".4f"}}, {{"field", "amp"}, {"format", ".4g"}}}}}}};
  json layers = json::array({line});
  // Modes red, harmonics orange, each labelled in its colour.
  const json kind = {{"field", "kind"}, {"type", "nominal"}, {"title", nullptr},
                     {"scale", {{"domain", {"mode", "harmonic"}}, {"range", {"#d62728", "#ff7f0e"}}}}};
  if (!marks.empty()) {
    layers.push_back({{"data", {{"values", marks}}},
                      {"mark", {{"type", "rule"}, {"strokeDash", {4, 3}}}},
                      {"encoding", {{"x", quantitative("f")}, {"color", kind}, {"tooltip", {{"field", "label"}}}}}});
    layers.push_back({{"data", {{"values", marks}}},
                      {"mark", {{"type", "text"}, {"align", "left"}, {"dx", 4}, {"dy", -6}}},
                      {"encoding", {{"x", quantitative("f")}, {"y", {{"field", "row"}, {"type", "quantitative"},
                                    {"scale", {{"domain", {0, 1}}}}, {"axis", nullptr}}}, {"color", kind},
                                    {"text", {{"field", "label"}}}}}});
  }
  spec["layer"] = layers;
  spec["resolve"] = {{"scale", {{"y", "independent"}}}};
  return spec;
}

}  // namespace

void add_spectrum_figure(const ReportData& d, FigureSet* out) {
  std::vector<double> f, a;
  amplitude_spectrum(d.signal, &f, &a);
  if (f.empty()) {
    out->notes.push_back("Fig. 3 (spectrum): no track signal " + d.signal_name);
    return;
  }
  const std::vector<Mode>& modes = d.modes;
  double fmax_show = f.back();
  if (std::isfinite(d.f1)) {
    double top = 0;
    for (const Mode& m : modes)
      if (std::isfinite(m.f)) top = std::max(top, m.f);
    fmax_show = std::min(f.back(), std::max(5.0 * d.f1, 2.0 * top));
  }
  json marks = json::array();
  for (size_t k = 0; k < modes.size(); ++k)
    if (std::isfinite(modes[k].f))
      marks.push_back({{"f", modes[k].f}, {"label", mode_label(modes[k], false) + " = " + fmt(modes[k].f, 5) + " Hz"},
                       {"kind", modes[k].harmonic() ? "harmonic" : "mode"}, {"row", 0.96 - 0.07 * (k % 3)}});
  const SignalUnit& unit = d.unit;
  out->figures.push_back({"fig-spectrum", "Spectrum and identified modes (paper Figs. 3, 13)",
                          "Amplitude spectrum of " + d.signal_name + " [" + unit.name +
                              "] (FFTW, Hann window, mean and trend removed, lost frames left out); the vertical lines "
                              "are the modes identify found (red), and the peaks it found at N x f1 (orange), harmonics "
                              "of a nonlinear oscillation, not modes.",
                          "fig3_spectrum.png", spectrum_spec(f, a, marks, fmax_show, unit)});
  out->figures.back().warnings = warnings_with_code(d, "harmonic");

  std::vector<double> amm;
  for (double v : a) amm.push_back(std::max(unit.scale * v, 1e-9));
  out->gnuplot.write_data("fig3_spectrum.dat", {f, amm});
  std::ostringstream gp;
  gp << "set title 'Spectrum of " << d.signal_name
     << " and identified modes'\nset logscale y\nset xlabel 'frequency [Hz]'\nset ylabel 'amplitude [" << unit.name
     << "]'\nset xrange [0:" << fmax_show << "]\n";
  for (size_t k = 0; k < modes.size(); ++k)
    if (std::isfinite(modes[k].f)) {
      const char* colour = modes[k].harmonic() ? "#ff7f0e" : "#d62728";
      gp << "set arrow from " << modes[k].f << ", graph 0 to " << modes[k].f << ", graph 1 nohead dt 2 lc rgb '"
         << colour << "'\nset label '" << mode_label(modes[k], false) << " = " << fmt(modes[k].f, 5) << " Hz' at "
         << modes[k].f << ", graph " << 0.95 - 0.05 * (k % 3) << " offset 0.5,0 tc rgb '" << colour << "'\n";
    }
  gp << "plot 'fig3_spectrum.dat' u 1:2 w l lc rgb '#1f77b4' t '" << d.signal_name << "'\n";
  out->gnuplot.plot("fig3_spectrum.png", gp.str());
}

}  // namespace flexid::app::report
