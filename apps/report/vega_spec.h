// Building blocks of the Vega-Lite figure specifications.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace flexid::app::report {

/// A top-level spec: schema, size and the page's fonts.
nlohmann::json base_spec(int width, int height);

/// Pan with a drag, zoom with the wheel, double-click to reset (the name is unique within a figure).
nlohmann::json zoom_param(const std::string& name = "zoom");

/// The numbers or null (a gap in a line).
nlohmann::json finite_or_null(double v);

/// A quantitative encoding channel of `field` titled `title` (null title: none).
nlohmann::json quantitative(const std::string& field, const nlohmann::json& title = nullptr);

/// Colour and dash by the field "series" into `encoding`: the series' names in legend order, their
/// colours, and which are dashed (6 on, 3 off; the others solid).
void encode_series(nlohmann::json* encoding, const std::vector<std::string>& names,
                   const std::vector<std::string>& colours, const std::vector<bool>& dashed);

/// The indices of a series of `size` points thinned to at most about n (for the page; PNGs get everything).
std::vector<size_t> decimate(size_t size, size_t n);

}  // namespace flexid::app::report
