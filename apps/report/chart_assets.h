// The charting library inlined into every report (Vega and Vega-Lite, fetched from npm when flexid
// was built; see chart_assets.cmake).
#pragma once

#include <string>

namespace flexid::app::report {

struct ChartLibrary {
  std::string script;    ///< the minified scripts, one after the other; empty when unavailable
  std::string licences;  ///< their licence texts
  std::string names;     ///< "vega 6.2.0, vega-lite 6.4.1"
  std::string problem;   ///< why the script is empty, when it is
};

ChartLibrary chart_library();

}  // namespace flexid::app::report
