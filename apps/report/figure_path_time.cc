// Paper Fig. 8 (beam): the measured and fitted tip path over time, the residual below.
#include <cmath>

#include "report/figures.h"
#include "report/segment_marks.h"
#include "report/vega_spec.h"

namespace flexid::app::report {

using json = nlohmann::json;

namespace {

// The paths; with identify's free decays, a layer of them underneath (segment_marks.h).
json top_panel(const json& rows, const std::vector<Segment>& segments) {
  json line = {{"data", {{"values", rows}}}, {"mark", {{"type", "line"}, {"strokeWidth", 1.3}}}, {"params", zoom_param()}};
  json enc = {{"x", quantitative("t", "t [s]")}, {"y", quantitative("mm", "position [mm]")}};
  encode_series(&enc, {"x measured", "x fitted", "y measured", "y fitted"},
                {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"}, {false, true, false, true});
  enc["tooltip"] = {{{"field", "t"}, {"format", ".4f"}}, {{"field", "mm"}, {"format", ".3f"}}, {{"field", "series"}}};
  line["encoding"] = enc;
  json top = {{"width", 860}, {"height", 300}};
  const json marks = segment_layers(segments);
  if (marks.empty()) {
    top.update(line);
    return top;
  }
  json layers = marks;
  layers.push_back(line);
  top["layer"] = layers;
  top["resolve"] = {{"scale", {{"color", "independent"}}}};
  return top;
}

json residual_panel(const json& res) {
  return {{"width", 860},
          {"height", 140},
          {"data", {{"values", res}}},
          {"mark", {{"type", "line"}, {"strokeWidth", 1}}},
          {"encoding",
           {{"x", quantitative("t", "t [s]")},
            {"y", quantitative("mm", "residual [mm]")},
            {"color", {{"field", "series"}, {"type", "nominal"}, {"title", "residual"},
                       {"scale", {{"domain", {"x", "y"}}, {"range", {"#1f77b4", "#2ca02c"}}}}}}}}};
}

const char* const kMeasured =
    "plot 'fig8_path_time.dat' u 1:2 w l lc rgb '#1f77b4' t 'x measured', '' u 1:4 w l lc rgb '#2ca02c' t 'y measured'";

const char* const kFitted =
    "set multiplot layout 2,1 title 'Measured and fitted tip path'\n"
    "set lmargin 10\nset key outside right top\nset size 1,0.66\nset origin 0,0.34\nset ylabel 'position [mm]'\n"
    "unset xlabel\n"
    "plot 'fig8_path_time.dat' u 1:2 w l lc rgb '#1f77b4' t 'x measured', '' u 1:3 w l dt 2 lc rgb '#ff7f0e' t 'x fitted',"
    " '' u 1:4 w l lc rgb '#2ca02c' t 'y measured', '' u 1:5 w l dt 2 lc rgb '#d62728' t 'y fitted'\n"
    "set size 1,0.34\nset origin 0,0\nset ylabel 'residual [mm]'\nset xlabel 't [s]'\nunset title\n"
    "plot 'fig8_path_time.dat' u 1:6 w l lc rgb '#1f77b4' t 'x', '' u 1:7 w l lc rgb '#2ca02c' t 'y'\n"
    "unset multiplot\n";

}  // namespace

void add_path_time_figure(const ReportData& d, FigureSet* out) {
  const TipPath& p = d.path;
  if (p.size() == 0) {
    out->notes.push_back("Fig. 8 (tip path over time): no calibrated track and no fit trace");
    return;
  }
  Figure fg{"fig-path-time", "Measured and fitted tip path (paper Fig. 8)",
            "The tracked marker (solid) and the fitted ANCF simulation (dashed), x and y over time; the residual "
            "measured - fitted below.",
            "fig8_path_time.png", {}};
  if (!p.fitted) fg.caption = "The tracked marker, x and y over time (no fit trace: the fit did not run or failed).";
  json rows = json::array(), res = json::array();
  for (size_t i : decimate(p.size(), 2500)) {
    rows.push_back({{"t", p.t[i]}, {"mm", finite_or_null(1e3 * p.x[i])}, {"series", "x measured"}});
    if (p.fitted) rows.push_back({{"t", p.t[i]}, {"mm", finite_or_null(1e3 * p.x_fit[i])}, {"series", "x fitted"}});
    rows.push_back({{"t", p.t[i]}, {"mm", finite_or_null(1e3 * p.y[i])}, {"series", "y measured"}});
    if (!p.fitted) continue;
    rows.push_back({{"t", p.t[i]}, {"mm", finite_or_null(1e3 * p.y_fit[i])}, {"series", "y fitted"}});
    res.push_back({{"t", p.t[i]}, {"mm", finite_or_null(1e3 * (p.x[i] - p.x_fit[i]))}, {"series", "x"}});
    res.push_back({{"t", p.t[i]}, {"mm", finite_or_null(1e3 * (p.y[i] - p.y_fit[i]))}, {"series", "y"}});
  }
  json spec = base_spec(860, 300);
  spec.erase("width");
  spec.erase("height");
  json vc = json::array({top_panel(rows, d.segments)});
  if (!res.empty()) vc.push_back(residual_panel(res));
  spec["vconcat"] = vc;
  spec["resolve"] = {{"scale", {{"color", "independent"}}}};
  fg.spec = spec;
  out->figures.push_back(fg);

  std::vector<double> xm, ym, xf, yf, rx, ry;
  for (size_t i = 0; i < p.size(); ++i) {
    xm.push_back(1e3 * p.x[i]);
    ym.push_back(1e3 * p.y[i]);
    xf.push_back(1e3 * p.x_fit[i]);
    yf.push_back(1e3 * p.y_fit[i]);
    rx.push_back(xm.back() - xf.back());
    ry.push_back(ym.back() - yf.back());
  }
  out->gnuplot.write_data("fig8_path_time.dat", {p.t, xm, xf, ym, yf, rx, ry});
  if (!d.segments.empty()) fg.caption += " Shaded: the free decays identify found, a line where each began and ended (the legend names why).";
  out->figures.back().caption = fg.caption;
  out->gnuplot.plot("fig8_path_time.png",
                    segment_gnuplot(d.segments) + (p.fitted ? std::string(kFitted)
                             : std::string("set title 'Measured tip path'\nset xlabel 't [s]'\nset ylabel "
                                           "'position [mm]'\n") + kMeasured));
}

}  // namespace flexid::app::report
