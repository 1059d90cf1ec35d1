// Two cameras: the triangulation's reprojection error per frame, from the track's reprojection_px.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "report/figures.h"
#include "report/time_series.h"

namespace flexid::app::report {

namespace {

// The RMS and the largest of the finite values; {NaN, NaN} without one.
std::pair<double, double> rms_and_worst(const std::vector<double>& v) {
  double ss = 0, worst = 0;
  long n = 0;
  for (double x : v)
    if (std::isfinite(x)) {
      ss += x * x;
      worst = std::max(worst, x);
      ++n;
    }
  if (n == 0) return {kNaN, kNaN};
  return {std::sqrt(ss / static_cast<double>(n)), worst};
}

}  // namespace

void add_reprojection_figure(const ReportData& d, FigureSet* out) {
  if (!d.track || !d.track->has_values("reprojection_px")) return;  // one camera: nothing to say
  const std::vector<double>& e = d.track->column("reprojection_px");
  const std::vector<TimeChannel> ch = {{"reprojection", e, std::vector<double>(e.size(), kNaN)}};
  const auto [rms, worst] = rms_and_worst(e);
  char caption[420];
  std::snprintf(caption, sizeof caption,
                "Two cameras: the triangulation's RMS reprojection error in each frame, over the four pixel "
                "coordinates of the triangulated point's projections into both cameras against their tracked "
                "(oblique-disk corrected) pixels; RMS %.4f px, worst %.4f px. A frame lost in either view has none. "
                "A value that grows with the motion points at the calibration or the synchronisation.",
                rms, worst);
  out->figures.push_back({"fig-reprojection", "Stereo reprojection error over time", caption, "fig_reprojection.png",
                          time_series_spec(d.track->column("t_s"), ch, "px")});
  time_series_png(&out->gnuplot, "fig_reprojection", "Stereo reprojection error", d.track->column("t_s"), ch, "px");
}

}  // namespace flexid::app::report
