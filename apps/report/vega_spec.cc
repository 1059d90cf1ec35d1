#include "report/vega_spec.h"

#include <algorithm>
#include <cmath>

namespace flexid::app::report {

using json = nlohmann::json;

json base_spec(int width, int height) {
  return {{"$schema", "https://vega.github.io/schema/vega-lite/v6.json"},
          {"width", width},
          {"height", height},
          {"config", {{"font", "sans-serif"}, {"axis", {{"labelFontSize", 11}, {"titleFontSize", 12}}}}}};
}

json zoom_param(const std::string& name) {
  return json::array({{{"name", name}, {"select", "interval"}, {"bind", "scales"}}});
}

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json quantitative(const std::string& field, const json& title) {
  json c = {{"field", field}, {"type", "quantitative"}};
  if (!title.is_null()) c["title"] = title;
  return c;
}

void encode_series(json* enc, const std::vector<std::string>& names, const std::vector<std::string>& colours,
                   const std::vector<bool>& dashed) {
  json dash = json::array();
  for (bool d : dashed) dash.push_back(d ? json::array({6, 3}) : json::array());
  (*enc)["color"] = {{"field", "series"}, {"type", "nominal"}, {"title", nullptr},
                     {"scale", {{"domain", names}, {"range", colours}}}};
  (*enc)["strokeDash"] = {{"field", "series"}, {"type", "nominal"}, {"legend", nullptr},
                          {"scale", {{"domain", names}, {"range", dash}}}};
}

std::vector<size_t> decimate(size_t size, size_t n) {
  std::vector<size_t> idx;
  const size_t step = std::max<size_t>(1, (size + n - 1) / n);
  for (size_t i = 0; i < size; i += step) idx.push_back(i);
  return idx;
}

}  // namespace flexid::app::report
