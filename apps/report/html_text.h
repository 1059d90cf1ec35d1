// Text for the report's page: HTML escaping, numbers for a table, base64 for inlined images.
#pragma once

#include <string>
#include <vector>

namespace flexid::app::report {

std::string html_escape(const std::string& s);

/// `digits` significant digits (printf %g); a NaN or infinity is "&ndash;".
std::string fmt(double v, int digits = 4);

std::string base64(const std::vector<unsigned char>& bytes);

/// `data:image/png;base64,...` of a PNG file; empty when it cannot be read.
std::string png_data_uri(const std::string& file);

}  // namespace flexid::app::report
