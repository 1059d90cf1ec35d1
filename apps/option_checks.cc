#include "option_checks.h"

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace flexid::app::check {

namespace {

std::string show(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

// The text as a finite number, or false (trailing characters, NaN, infinity, out of range).
bool parse_number(const std::string& text, double* x) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *x = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && errno != ERANGE && std::isfinite(*x);
}

bool parse_whole(const std::string& text, long long* x) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *x = std::strtoll(text.c_str(), &end, 10);
  return end == text.c_str() + text.size() && errno != ERANGE;
}

// A validator of finite numbers: `ok` says whether x is allowed, `expected` what is ("a positive number (> 0)").
CLI::Validator numbers(const std::string& name, const std::string& expected, std::function<bool(double)> ok) {
  return CLI::Validator(
      [expected, ok](std::string& text) -> std::string {
        double x = 0.0;
        if (parse_number(text, &x) && ok(x)) return "";
        return "must be " + expected + ", not '" + text + "'";
      },
      name);
}

CLI::Validator wholes(const std::string& name, const std::string& expected, std::function<bool(long long)> ok) {
  return CLI::Validator(
      [expected, ok](std::string& text) -> std::string {
        long long x = 0;
        if (parse_whole(text, &x) && ok(x)) return "";
        return "must be " + expected + ", not '" + text + "'";
      },
      name);
}

}  // namespace

CLI::Validator positive() {
  return numbers("POSITIVE", "a positive number (> 0)", [](double x) { return x > 0.0; });
}

CLI::Validator non_negative() {
  return numbers("NONNEGATIVE", "a number >= 0", [](double x) { return x >= 0.0; });
}

CLI::Validator finite() {
  return numbers("FINITE", "a finite number", [](double) { return true; });
}

CLI::Validator number_in(double lo, double hi, bool lo_open, bool hi_open) {
  const std::string range = (lo_open ? "(" : "[") + show(lo) + ", " + show(hi) + (hi_open ? ")" : "]");
  return numbers(range, "a number in " + range, [=](double x) {
    return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  });
}

CLI::Validator whole_at_least(long long lo) {
  const std::string bound = ">= " + std::to_string(lo);
  return wholes(bound, "a whole number " + bound, [lo](long long x) { return x >= lo; });
}

CLI::Validator whole_in(long long lo, long long hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return wholes(range, "a whole number in " + range, [lo, hi](long long x) { return x >= lo && x <= hi; });
}

CLI::Validator one_of(std::initializer_list<long long> allowed) {
  const std::vector<long long> values(allowed);
  std::string list, set;
  for (size_t i = 0; i < values.size(); ++i) {
    list += (i == 0 ? "" : i + 1 == values.size() ? " or " : ", ") + std::to_string(values[i]);
    set += (i == 0 ? "{" : ",") + std::to_string(values[i]);
  }
  return wholes(set + "}", list, [values](long long x) {
    for (long long v : values)
      if (x == v) return true;
    return false;
  });
}

}  // namespace flexid::app::check
