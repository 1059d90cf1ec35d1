#include "convert.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

namespace flexid::python {

namespace {

using nlohmann::json;

// An array of numbers and nulls with at least one number.
bool numeric_array(const json& j) {
  if (!j.is_array() || j.empty()) return false;
  bool any = false;
  for (const json& e : j) {
    if (e.is_number()) {
      any = true;
    } else if (!e.is_null()) {
      return false;
    }
  }
  return any;
}

double number_or_nan(const json& e) {
  return e.is_number() ? e.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

// Rows of equal length, each a numeric array.
bool numeric_matrix(const json& j) {
  if (!j.is_array() || j.empty() || !numeric_array(j.front())) return false;
  for (const json& row : j)
    if (!numeric_array(row) || row.size() != j.front().size()) return false;
  return true;
}

py::object array_to_python(const json& j) {
  if (numeric_array(j)) {
    py::array_t<double> a(static_cast<py::ssize_t>(j.size()));
    auto m = a.mutable_unchecked<1>();
    for (size_t i = 0; i < j.size(); ++i) m(static_cast<py::ssize_t>(i)) = number_or_nan(j[i]);
    return std::move(a);
  }
  if (numeric_matrix(j)) {
    const auto rows = static_cast<py::ssize_t>(j.size()), cols = static_cast<py::ssize_t>(j.front().size());
    py::array_t<double> a({rows, cols});
    auto m = a.mutable_unchecked<2>();
    for (py::ssize_t r = 0; r < rows; ++r)
      for (py::ssize_t c = 0; c < cols; ++c) m(r, c) = number_or_nan(j[r][c]);
    return std::move(a);
  }
  py::list l;
  for (const json& e : j) l.append(to_python(e));
  return std::move(l);
}

}  // namespace

py::object to_python(const json& j) {
  switch (j.type()) {
    case json::value_t::null:
      return py::none();
    case json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case json::value_t::number_integer:
      return py::int_(j.get<long long>());
    case json::value_t::number_unsigned:
      return py::int_(j.get<unsigned long long>());
    case json::value_t::number_float:
      return py::float_(j.get<double>());
    case json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case json::value_t::array:
      return array_to_python(j);
    case json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = to_python(it.value());
      return std::move(d);
    }
    default:
      return py::none();
  }
}

py::array_t<double> to_numpy(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::dict to_python(const Columns& c) {
  py::dict d;
  for (const std::string& n : c.names) d[py::str(n)] = to_numpy(c.values.at(n));
  return d;
}

Columns parse_numeric_csv(const std::string& text) {
  Columns c;
  std::istringstream in(text);
  std::string line, cell;
  if (!std::getline(in, line)) return c;
  std::istringstream header(line);
  while (std::getline(header, cell, ',')) {
    c.names.push_back(cell);
    c.values[cell];
  }
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    size_t k = 0, start = 0;
    for (;;) {
      const size_t end = line.find(',', start);
      const std::string s = line.substr(start, end == std::string::npos ? std::string::npos : end - start);
      if (k < c.names.size())
        c.values[c.names[k]].push_back(s.empty() ? std::numeric_limits<double>::quiet_NaN() : std::strtod(s.c_str(), nullptr));
      ++k;
      if (end == std::string::npos) break;
      start = end + 1;
    }
    for (; k < c.names.size(); ++k) c.values[c.names[k]].push_back(std::numeric_limits<double>::quiet_NaN());
  }
  return c;
}

}  // namespace flexid::python
