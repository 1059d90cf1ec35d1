// The marker in footage pixels, measured and fitted (u, v over time), when the fit compared pixels
// through a perspective camera and wrote them to its trace.
#include "report/figures.h"
#include "report/time_series.h"

namespace flexid::app::report {

void add_pixel_figure(const ReportData& d, FigureSet* out) {
  const PixelPath& p = d.pixels;
  if (p.size() == 0) return;  // a fit in world coordinates: nothing to say
  const std::vector<TimeChannel> ch = {{"u", p.u, p.u_fit}, {"v", p.v, p.v_fit}};
  out->figures.push_back({"fig-pixels", "Measured and fitted marker in pixels",
                          "The tracked marker (solid) and the fitted simulation seen through the calibrated camera "
                          "(dashed), u (right) and v (down) over time; the residuals measured - fitted below.",
                          "fig_pixels.png", time_series_spec(p.t, ch, "px")});
  time_series_png(&out->gnuplot, "fig_pixels", "Measured and fitted marker in pixels", p.t, ch, "px");
}

}  // namespace flexid::app::report
