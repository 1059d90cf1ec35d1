// The plate's path figures: x, y, z over time and the tip path in space as three projections, each
// measured (where the track has the coordinate) and fitted.
#include <cmath>

#include "report/figures.h"
#include "report/time_series.h"
#include "report/vega_spec.h"

namespace flexid::app::report {

using json = nlohmann::json;

namespace {

std::vector<double> mm(const std::vector<double>& m) {
  std::vector<double> o;
  for (double v : m) o.push_back(1e3 * v);
  return o;
}

bool any_finite(const std::vector<double>& v) {
  for (double x : v)
    if (std::isfinite(x)) return true;
  return false;
}

// One projection: `h` across, `v` up, of the rows {i, x, y, z, series}.
json projection(const std::string& title, const std::string& h, const std::string& v) {
  json hx = quantitative(h, h + " [mm]"), vy = quantitative(v, v + " [mm]");
  hx["scale"] = vy["scale"] = {{"zero", false}};
  json enc = {{"x", hx}, {"y", vy}, {"order", quantitative("i")}};
  encode_series(&enc, {"measured", "fitted"}, {"#1f77b4", "#ff7f0e"}, {false, true});
  return {{"title", title},
          {"width", 270},
          {"height", 270},
          {"mark", {{"type", "line"}, {"strokeWidth", 1}}},
          {"params", zoom_param("zoom_" + h + v)},
          {"encoding", enc}};
}

// The gnuplot of one projection: columns (h, v) of the measured and fitted, where they have data.
std::string projection_plot(const std::string& title, const std::string& h, const std::string& v, int hm, int vm,
                            bool measured, bool fitted) {
  std::string plot;
  if (measured)
    plot = "'fig10_plate_space.dat' u " + std::to_string(hm) + ":" + std::to_string(vm) +
           " w l lc rgb '#1f77b4' t 'measured'";
  if (fitted)
    plot += std::string(plot.empty() ? "" : ", ") + "'fig10_plate_space.dat' u " + std::to_string(hm + 3) + ":" +
            std::to_string(vm + 3) + " w l dt 2 lc rgb '#ff7f0e' t 'fitted'";
  const std::string head = "set title '" + title + "'\nset xlabel '" + h + " [mm]'\nset ylabel '" + v + " [mm]'\n";
  return plot.empty() ? head + "set label 'no data' at graph 0.4, graph 0.5\nplot 2 notitle lc rgb '#ffffff'\nunset label\n"
                      : head + "plot " + plot + "\n";
}

}  // namespace

void add_plate_time_figure(const ReportData& d, FigureSet* out) {
  const TipPath& p = d.path;
  if (p.size() == 0) {
    out->notes.push_back("Plate path over time: no calibrated track and no fit trace");
    return;
  }
  const std::vector<TimeChannel> ch = {
      {"x", mm(p.x), mm(p.x_fit)}, {"y", mm(p.y), mm(p.y_fit)}, {"z", mm(p.z), mm(p.z_fit)}};
  std::string caption = "The tracked marker (solid) and the fitted ANCF plate simulation (dashed), x, y and z over "
                        "time; the residuals measured - fitted below.";
  if (!p.has_z()) caption += " The track has no z (one camera): z is the simulation's only.";
  if (!p.fitted) caption = "The tracked marker over time (no fit trace: the fit did not run or failed).";
  out->figures.push_back({"fig-plate-time", "Measured and fitted tip position x, y, z over time (paper Figs. 11, 15)",
                          caption, "fig11_plate_time.png", time_series_spec(p.t, ch, "mm")});
  time_series_png(&out->gnuplot, "fig11_plate_time", "Measured and fitted tip position", p.t, ch, "mm");
}

void add_plate_space_figure(const ReportData& d, FigureSet* out) {
  const TipPath& p = d.path;
  if (p.size() == 0) {
    out->notes.push_back("Plate path in space: no calibrated track and no fit trace");
    return;
  }
  const std::vector<double> xs = mm(p.x), ys = mm(p.y), zs = mm(p.z), xf = mm(p.x_fit), yf = mm(p.y_fit),
                            zf = mm(p.z_fit);
  const bool fitted = any_finite(xf), zm = any_finite(zs), zfit = any_finite(zf);
  json rows = json::array();
  for (size_t i : decimate(p.size(), 2500)) {
    rows.push_back({{"i", i}, {"x", finite_or_null(xs[i])}, {"y", finite_or_null(ys[i])}, {"z", finite_or_null(zs[i])},
                    {"series", "measured"}});
    if (fitted)
      rows.push_back({{"i", i}, {"x", finite_or_null(xf[i])}, {"y", finite_or_null(yf[i])},
                      {"z", finite_or_null(zf[i])}, {"series", "fitted"}});
  }
  json spec = base_spec(270, 270);
  spec.erase("width");
  spec.erase("height");
  spec["data"] = {{"values", rows}};
  spec["hconcat"] = {projection("side view (x-y)", "x", "y"), projection("top view (x-z)", "x", "z"),
                     projection("end view (z-y)", "z", "y")};
  std::string caption = "The marker's path in the world frame (x along the undeformed plate, y up, z = x × y) seen "
                        "from the side, from above and from the free end; measured (solid) and fitted (dashed).";
  if (!zm) caption += " The track has no z (one camera): the top and end views show the fit only.";
  out->figures.push_back({"fig-plate-space", "Tip path in space: side, top and end views (paper Fig. 10)", caption,
                          "fig10_plate_space.png", spec});
  out->gnuplot.write_data("fig10_plate_space.dat", {xs, ys, zs, xf, yf, zf});
  out->gnuplot.plot("fig10_plate_space.png",
                    "set multiplot layout 1,3 title 'Tip path in space'\nset size square\nset key below\nset xtics rotate by 30 right\n" +
                        projection_plot("side view (x-y)", "x", "y", 1, 2, true, fitted) +
                        projection_plot("top view (x-z)", "x", "z", 1, 3, zm, zfit) +
                        projection_plot("end view (z-y)", "z", "y", 3, 2, zm, zfit) + "unset multiplot\n",
                    1500, 560);
}

}  // namespace flexid::app::report
