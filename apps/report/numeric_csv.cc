#include "report/numeric_csv.h"

#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "input_error.h"

namespace flexid::app::report {

const std::vector<double>* NumericTable::find(const std::string& c) const {
  const auto it = col.find(c);
  return it == col.end() ? nullptr : &it->second;
}

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string c;
  while (std::getline(ss, c, ',')) cells.push_back(c);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}
}  // namespace

NumericTable read_numeric_csv(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, "cannot be opened");
  std::string line;
  if (!std::getline(in, line)) throw InputError(file, "is empty");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> names = split(line);
  NumericTable t;
  for (const auto& n : names) t.col[n];
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line);
    if (cells.size() != names.size())
      throw InputError(file, lineno, "has " + std::to_string(cells.size()) + " cells, the header " +
                                         std::to_string(names.size()));
    for (size_t k = 0; k < names.size(); ++k) {
      double v = std::numeric_limits<double>::quiet_NaN();
      if (!cells[k].empty()) {
        char* end = nullptr;
        v = std::strtod(cells[k].c_str(), &end);
        if (end == cells[k].c_str()) throw InputError(file, lineno, "'" + cells[k] + "' is not a number");
      }
      t.col[names[k]].push_back(v);
    }
    ++t.rows;
  }
  return t;
}

}  // namespace flexid::app::report
