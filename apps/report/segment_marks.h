// identify's free decays on the report's time plot of the track: each span shaded, a line where it
// began (its cause, e.g. "start: release") and one where it ended ("end: noise floor"), with a legend.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "report/report_data.h"

namespace flexid::app::report {

/// The legend entry of a segment's start or end line: "start: release", "end: noise floor".
std::string segment_mark_label(const std::string& which, const std::string& cause);

/// Vega-Lite layers for the time panel (x field "t"): a shaded rect per segment and a rule per start
/// and end coloured by segment_mark_label; empty when there are no segments.
nlohmann::json segment_layers(const std::vector<Segment>& segments);

/// gnuplot commands drawing the same (shaded rectangles, vertical lines, labels) on the next plots.
std::string segment_gnuplot(const std::vector<Segment>& segments);

}  // namespace flexid::app::report
