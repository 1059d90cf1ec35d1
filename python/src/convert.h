// Values between C++ and Python: flexid's JSON as Python objects (numeric arrays as numpy float64
// arrays), columns of numbers as a dict of numpy arrays, and a CSV of numbers as columns. All loops
// over samples are here, in C++.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

namespace flexid::python {

namespace py = pybind11;

/// Named columns of numbers in the order of `names` (a CSV's header).
struct Columns {
  std::vector<std::string> names;
  std::map<std::string, std::vector<double>> values;
};

/// A JSON value as Python: objects as dicts, arrays of numbers (nulls as NaN) as 1-D float64 arrays,
/// rectangular arrays of such arrays as 2-D float64 arrays, other arrays as lists.
py::object to_python(const nlohmann::json& j);

/// One numpy float64 array.
py::array_t<double> to_numpy(const std::vector<double>& v);

/// {name: float64 array} in the order of c.names.
py::dict to_python(const Columns& c);

/// A CSV of numbers with a header (an empty cell is NaN), e.g. TRACE.csv's text.
Columns parse_numeric_csv(const std::string& text);

}  // namespace flexid::python
