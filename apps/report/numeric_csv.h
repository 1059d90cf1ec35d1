// A small CSV of numbers read by column name (the fit's trace.csv): empty cells are NaN, columns
// the report does not know are kept and ignored.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace flexid::app::report {

struct NumericTable {
  std::map<std::string, std::vector<double>> col;
  size_t rows = 0;
  bool has(const std::string& c) const { return col.count(c) != 0; }
  /// The column, or nullptr when absent.
  const std::vector<double>* find(const std::string& c) const;
};

/// Throws InputError naming the file (and line) when it cannot be opened, is empty, has a row of
/// another width than the header, or a cell that is not a number.
NumericTable read_numeric_csv(const std::string& file);

}  // namespace flexid::app::report
