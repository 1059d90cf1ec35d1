#include "yaml_section.h"

#include <algorithm>
#include <cmath>
#include <climits>
#include <filesystem>
#include <sstream>

#include "edit_distance.h"
#include "input_error.h"

namespace flexid::app {

namespace {
std::string show(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

// "a positive number (> 0)", "a number >= 0", "a number in (-1, 0.5)".
std::string expected_range(double lo, double hi, bool lo_open, bool hi_open) {
  const bool any_lo = std::isinf(lo), any_hi = std::isinf(hi);
  if (lo == 0.0 && lo_open && any_hi) return "a positive number (> 0)";
  if (any_hi) return std::string("a number ") + (lo_open ? "> " : ">= ") + show(lo);
  if (any_lo) return std::string("a number ") + (hi_open ? "< " : "<= ") + show(hi);
  return std::string("a number in ") + (lo_open ? "(" : "[") + show(lo) + ", " + show(hi) + (hi_open ? ")" : "]");
}
}  // namespace

YAML::Node load_yaml_file(const std::string& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw InputError(file, "no such file");
  try {
    return YAML::LoadFile(file);
  } catch (const YAML::ParserException& e) {
    throw InputError(file, e.mark.line + 1, "YAML syntax error: " + e.msg);
  } catch (const YAML::BadFile&) {
    throw InputError(file, "cannot be read");
  }
}

YamlSection::YamlSection(std::string file, YAML::Node node, std::string where, std::vector<std::string> allowed)
    : file_(std::move(file)), node_(std::move(node)), where_(std::move(where)) {
  if (!node_.IsMap()) {
    const int line = node_.Mark().line >= 0 ? node_.Mark().line + 1 : 0;
    throw InputError(file_, line, (where_.empty() ? std::string("the file") : "'" + where_ + "'") +
                                      " must be a mapping of keys to values");
  }
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar())  // "? [a, b]" or "? {x: 1}": YAML allows it, a flexid file never has it
      throw InputError(file_, kv.first.Mark().line + 1,
                       "a key " + (where_.empty() ? std::string("at the top") : "in '" + where_ + "'") +
                           " is a list or a mapping; keys are plain names");
    const std::string key = kv.first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    const std::string best = nearest_name(key, allowed, 3);
    std::string msg = "unknown key '" + qualified(key) + "'";
    if (!best.empty()) {
      msg += " (did you mean '" + qualified(best) + "'?)";
    } else {
      msg += " (expected one of:";
      for (const auto& a : allowed) msg += " " + a;
      msg += ")";
    }
    throw InputError(file_, kv.first.Mark().line + 1, msg);
  }
}

bool YamlSection::has(const std::string& key) const { return static_cast<bool>(node_[key]); }

YAML::Node YamlSection::get(const std::string& key) const {
  YAML::Node n = node_[key];
  if (!n) fail(key, "missing key '" + qualified(key) + "'");
  return n;
}

int YamlSection::line_of(const std::string& key) const {
  const YAML::Node n = node_[key];
  const YAML::Mark m = n ? n.Mark() : node_.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

void YamlSection::fail(const std::string& key, const std::string& what) const {
  throw InputError(file_, line_of(key), what);
}

double YamlSection::number(const std::string& key) const {
  const YAML::Node n = get(key);
  double x = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, x))
    fail(key, "'" + qualified(key) + "' must be a number, not '" + (n.IsScalar() ? n.Scalar() : "a collection") + "'");
  if (!std::isfinite(x)) fail(key, "'" + qualified(key) + "' must be a finite number");
  return x;
}

double YamlSection::number_or(const std::string& key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

int YamlSection::integer_or(const std::string& key, int fallback) const {
  if (!has(key)) return fallback;
  const YAML::Node n = get(key);
  int x = 0;
  if (!n.IsScalar() || !YAML::convert<int>::decode(n, x))
    fail(key, "'" + qualified(key) + "' must be a whole number, not '" + (n.IsScalar() ? n.Scalar() : "a collection") + "'");
  return x;
}

double YamlSection::number_in(const std::string& key, double lo, double hi, bool lo_open, bool hi_open) const {
  const double x = number(key);
  if ((lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi)) return x;
  fail(key, "'" + qualified(key) + "' must be " + expected_range(lo, hi, lo_open, hi_open) + ", not '" +
                get(key).Scalar() + "'");
}

double YamlSection::positive_or(const std::string& key, double fallback) const {
  return has(key) ? positive(key) : fallback;
}

double YamlSection::non_negative_or(const std::string& key, double fallback) const {
  return has(key) ? non_negative(key) : fallback;
}

int YamlSection::integer_in_or(const std::string& key, int lo, int hi, int fallback) const {
  if (!has(key)) return fallback;
  const int x = integer_or(key, fallback);
  if (x >= lo && x <= hi) return x;
  const std::string range = hi == INT_MAX ? ">= " + std::to_string(lo)
                                          : "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  fail(key, "'" + qualified(key) + "' must be a whole number " + range + ", not '" + get(key).Scalar() + "'");
}

std::string YamlSection::text(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsScalar()) fail(key, "'" + qualified(key) + "' must be a word");
  return n.Scalar();
}

std::string YamlSection::text_or(const std::string& key, const std::string& fallback) const {
  return has(key) ? text(key) : fallback;
}

bool YamlSection::boolean_or(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const YAML::Node n = get(key);
  bool b = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b)) fail(key, "'" + qualified(key) + "' must be true or false");
  return b;
}

Eigen::VectorXd YamlSection::numbers(const std::string& key, int count) const {
  const YAML::Node n = get(key);
  if (!n.IsSequence() || static_cast<int>(n.size()) != count)
    fail(key, "'" + qualified(key) + "' must be a list of " + std::to_string(count) + " numbers");
  Eigen::VectorXd v(count);
  for (int i = 0; i < count; ++i) {
    double x = 0.0;
    if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], x) || !std::isfinite(x))
      fail(key, "'" + qualified(key) + "' must be a list of " + std::to_string(count) + " finite numbers");
    v[i] = x;
  }
  return v;
}

Eigen::Vector2d YamlSection::vector2_or(const std::string& key, const Eigen::Vector2d& fallback) const {
  return has(key) ? Eigen::Vector2d(numbers(key, 2)) : fallback;
}

YamlSection YamlSection::section(const std::string& key, std::vector<std::string> allowed) const {
  return YamlSection(file_, get(key), qualified(key), std::move(allowed));
}

std::optional<YamlSection> YamlSection::optional_section(const std::string& key, std::vector<std::string> allowed) const {
  if (!has(key) || node_[key].IsNull()) return std::nullopt;
  return section(key, std::move(allowed));
}

}  // namespace flexid::app
