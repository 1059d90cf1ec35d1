#include "report/time_series.h"

#include <cmath>
#include <sstream>
#include <utility>

#include "report/vega_spec.h"

namespace flexid::app::report {

using json = nlohmann::json;

namespace {
bool any_finite(const std::vector<double>& v) {
  for (double x : v)
    if (std::isfinite(x)) return true;
  return false;
}
bool has_residual(const TimeChannel& c) { return c.has_measured() && c.has_fitted(); }
const char* const kResidualColours[] = {"#1f77b4", "#2ca02c", "#9467bd", "#8c564b"};

json channel_panel(const std::vector<double>& t, const TimeChannel& c, const std::string& unit) {
  json rows = json::array();
  for (size_t i : decimate(t.size(), 2500)) {
    if (c.has_measured()) rows.push_back({{"t", t[i]}, {"value", finite_or_null(c.measured[i])}, {"series", "measured"}});
    if (c.has_fitted()) rows.push_back({{"t", t[i]}, {"value", finite_or_null(c.fitted[i])}, {"series", "fitted"}});
  }
  json y = quantitative("value", c.name + " [" + unit + "]");
  y["scale"] = {{"zero", false}};
  json enc = {{"x", quantitative("t", "t [s]")}, {"y", y}};
  encode_series(&enc, {"measured", "fitted"}, {"#1f77b4", "#ff7f0e"}, {false, true});
  enc["tooltip"] = {{{"field", "t"}, {"format", ".4f"}}, {{"field", "value"}, {"format", ".4g"}}, {{"field", "series"}}};
  return {{"width", 860}, {"height", 170}, {"data", {{"values", rows}}},
          {"mark", {{"type", "line"}, {"strokeWidth", 1.3}}}, {"params", zoom_param("zoom_" + c.name)},
          {"encoding", enc}};
}

json residual_panel(const std::vector<double>& t, const std::vector<TimeChannel>& channels, const std::string& unit) {
  json rows = json::array(), names = json::array(), colours = json::array();
  for (size_t i : decimate(t.size(), 2500))
    for (const TimeChannel& c : channels)
      if (has_residual(c)) rows.push_back({{"t", t[i]}, {"value", finite_or_null(c.measured[i] - c.fitted[i])}, {"series", c.name}});
  size_t k = 0;
  for (const TimeChannel& c : channels)
    if (has_residual(c)) {
      names.push_back(c.name);
      colours.push_back(kResidualColours[k++ % 4]);
    }
  return {{"width", 860},
          {"height", 140},
          {"data", {{"values", rows}}},
          {"mark", {{"type", "line"}, {"strokeWidth", 1}}},
          {"encoding",
           {{"x", quantitative("t", "t [s]")},
            {"y", quantitative("value", "residual [" + unit + "]")},
            {"color", {{"field", "series"}, {"type", "nominal"}, {"title", "residual"},
                       {"scale", {{"domain", names}, {"range", colours}}}}}}}};
}
}  // namespace

bool TimeChannel::has_measured() const { return any_finite(measured); }
bool TimeChannel::has_fitted() const { return any_finite(fitted); }

json time_series_spec(const std::vector<double>& t, const std::vector<TimeChannel>& channels, const std::string& unit) {
  json spec = base_spec(860, 170);
  spec.erase("width");
  spec.erase("height");
  json vc = json::array();
  bool residuals = false;
  for (const TimeChannel& c : channels) {
    if (c.has_measured() || c.has_fitted()) vc.push_back(channel_panel(t, c, unit));
    residuals = residuals || has_residual(c);
  }
  if (residuals) vc.push_back(residual_panel(t, channels, unit));
  spec["vconcat"] = vc;
  spec["resolve"] = {{"scale", {{"color", "independent"}}}};
  return spec;
}

void time_series_png(Gnuplot* gp, const std::string& stem, const std::string& title, const std::vector<double>& t,
                     const std::vector<TimeChannel>& channels, const std::string& unit) {
  std::vector<std::vector<double>> cols = {t};
  for (const TimeChannel& c : channels) {
    cols.push_back(c.measured);
    cols.push_back(c.fitted);
  }
  for (const TimeChannel& c : channels) {
    std::vector<double> r(t.size());
    for (size_t i = 0; i < t.size(); ++i) r[i] = c.measured[i] - c.fitted[i];
    cols.push_back(r);
  }
  gp->write_data(stem + ".dat", cols);
  // One plot per panel: "ylabel|plot list"; the last panel gets the time axis' label.
  std::vector<std::pair<std::string, std::string>> plots;
  std::string res;
  size_t nres = 0;
  for (size_t j = 0; j < channels.size(); ++j) {
    const TimeChannel& c = channels[j];
    const std::string file = "'" + stem + ".dat'";
    std::string plot;
    if (c.has_measured())
      plot += file + " u 1:" + std::to_string(2 + 2 * j) + " w l lc rgb '#1f77b4' t '" + c.name + " measured'";
    if (c.has_fitted())
      plot += std::string(plot.empty() ? "" : ", ") + file + " u 1:" + std::to_string(3 + 2 * j) +
              " w l dt 2 lc rgb '#ff7f0e' t '" + c.name + " fitted'";
    if (plot.empty()) continue;
    plots.push_back({c.name + " [" + unit + "]", plot});
    if (has_residual(c))
      res += std::string(res.empty() ? "" : ", ") + file + " u 1:" + std::to_string(2 + 2 * channels.size() + j) +
             " w l lc rgb '" + kResidualColours[nres++ % 4] + "' t '" + c.name + "'";
  }
  if (plots.empty()) return;
  if (!res.empty()) plots.push_back({"residual [" + unit + "]", res});
  std::ostringstream s;
  s << "set multiplot layout " << plots.size() << ",1 title '" << title << "'\n"
    << "set lmargin 10\nset key outside right top\nunset xlabel\n";
  for (size_t k = 0; k < plots.size(); ++k) {
    if (k + 1 == plots.size()) s << "set xlabel 't [s]'\n";
    s << "set ylabel '" << plots[k].first << "'\nplot " << plots[k].second << "\n";
  }
  s << "unset multiplot\n";
  const int panels = static_cast<int>(plots.size());
  gp->plot(stem + ".png", s.str(), 1000, 60 + 200 * panels);
}

}  // namespace flexid::app::report
