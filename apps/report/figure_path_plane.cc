// Paper Fig. 10 (beam): the tip's path in the plane of the world frame, measured and fitted.
#include <cmath>

#include "report/figures.h"
#include "report/vega_spec.h"

namespace flexid::app::report {

using json = nlohmann::json;

void add_path_plane_figure(const ReportData& d, FigureSet* out) {
  const TipPath& p = d.path;
  if (p.size() == 0) {
    out->notes.push_back("Fig. 10 (tip path in the plane): no calibrated track");
    return;
  }
  std::vector<double> xs, ys, xf, yf;
  for (size_t i = 0; i < p.size(); ++i) {
    xs.push_back(1e3 * p.x[i]);
    ys.push_back(1e3 * p.y[i]);
    xf.push_back(1e3 * p.x_fit[i]);
    yf.push_back(1e3 * p.y_fit[i]);
  }
  json rows = json::array();
  for (size_t i : decimate(xs.size(), 2500)) {
    rows.push_back({{"i", i}, {"x", finite_or_null(xs[i])}, {"y", finite_or_null(ys[i])}, {"series", "measured"}});
    if (std::isfinite(xf[i])) rows.push_back({{"i", i}, {"x", xf[i]}, {"y", yf[i]}, {"series", "fitted"}});
  }
  json spec = base_spec(560, 480);
  spec["data"] = {{"values", rows}};
  spec["mark"] = {{"type", "line"}, {"strokeWidth", 1}};
  spec["params"] = zoom_param();
  json x = quantitative("x", "x [mm]"), y = quantitative("y", "y [mm]");
  x["scale"] = y["scale"] = {{"zero", false}};
  json enc = {{"x", x}, {"y", y}, {"order", quantitative("i")}};
  encode_series(&enc, {"measured", "fitted"}, {"#1f77b4", "#ff7f0e"}, {false, true});
  spec["encoding"] = enc;
  out->figures.push_back({"fig-path-plane", "Tip path in the plane (paper Fig. 10)",
                          "The marker's path in the world frame (x along the undeformed beam, y up), measured and fitted.",
                          "fig10_path_plane.png", spec});
  out->gnuplot.write_data("fig10_path_plane.dat", {xs, ys, xf, yf});
  out->gnuplot.plot("fig10_path_plane.png",
                    "set title 'Tip path in the plane'\nset xlabel 'x [mm]'\nset ylabel 'y [mm]'\nset size ratio -1\n"
                    "plot 'fig10_path_plane.dat' u 1:2 w l lc rgb '#1f77b4' t 'measured'" +
                        std::string(p.fitted ? ", '' u 3:4 w l dt 2 lc rgb '#ff7f0e' t 'fitted'" : "") + "\n",
                    800, 700);
}

}  // namespace flexid::app::report
