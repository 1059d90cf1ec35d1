// The marker in footage pixels, measured and fitted (u, v over time), when the fit compared pixels
// through a perspective camera and wrote them to its trace; the track's pixels alone when it has no
// world coordinates (tracked without a calibration).
#include "report/figures.h"
#include "report/time_series.h"

namespace flexid::app::report {

void add_pixel_figure(const ReportData& d, FigureSet* out) {
  const PixelPath& p = d.pixels;
  if (p.size() == 0) return;  // a fit in world coordinates: nothing to say
  const std::vector<TimeChannel> ch = {{"u", p.u, p.u_fit}, {"v", p.v, p.v_fit}};
  if (!ch[0].has_fitted() && !ch[1].has_fitted()) {  // an uncalibrated track, no fit
    out->figures.push_back({"fig-pixels", "Tracked marker in pixels",
                            "The tracked marker in footage pixels, u (right) and v (down) over time; the track has no "
                            "world coordinates (it was tracked without a calibration), so nothing is shown in metres.",
                            "fig_pixels.png", time_series_spec(p.t, ch, "px")});
    time_series_png(&out->gnuplot, "fig_pixels", "Tracked marker in pixels", p.t, ch, "px");
    return;
  }
  out->figures.push_back({"fig-pixels", "Measured and fitted marker in pixels",
                          "The tracked marker (solid) and the fitted simulation seen through the calibrated camera "
                          "(dashed), u (right) and v (down) over time; the residuals measured - fitted below.",
                          "fig_pixels.png", time_series_spec(p.t, ch, "px")});
  time_series_png(&out->gnuplot, "fig_pixels", "Measured and fitted marker in pixels", p.t, ch, "px");
}

}  // namespace flexid::app::report
