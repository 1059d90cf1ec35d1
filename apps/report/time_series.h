// A figure of measured-and-fitted quantities over time, one panel per quantity stacked above the
// residuals (the plate's x, y, z; the marker's u, v in pixels).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "report/gnuplot.h"

namespace flexid::app::report {

/// One quantity, in the figure's unit; NaN where absent. A channel with no finite value in either
/// series gets no panel; its measured or fitted line is drawn where it has values.
struct TimeChannel {
  std::string name;  ///< "x", "u"
  std::vector<double> measured, fitted;
  bool has_measured() const;
  bool has_fitted() const;
};

/// Vega-Lite: a panel per channel (measured solid, fitted dashed; rows {t, value, series}) and the
/// residuals measured - fitted below (rows {t, value, series = channel name}).
nlohmann::json time_series_spec(const std::vector<double>& t, const std::vector<TimeChannel>& channels,
                                const std::string& unit);

/// The PNG copy: `stem`.dat (t, then measured and fitted of each channel, then each residual) and
/// `stem`.png.
void time_series_png(Gnuplot* gnuplot, const std::string& stem, const std::string& title, const std::vector<double>& t,
                     const std::vector<TimeChannel>& channels, const std::string& unit);

}  // namespace flexid::app::report
