// Strict reading of one YAML mapping: unknown keys, missing keys and wrong types are InputErrors
// that name the file, the line and the key.
#pragma once

#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

namespace flexid::app {

/// Loads a YAML file; throws InputError for a missing file or a syntax error.
YAML::Node load_yaml_file(const std::string& file);

class YamlSection {
 public:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  /// `where` names the mapping for messages ("beam", "beam.cross_section"; "" for the top level).
  /// Every key of `node` must be one of `allowed`, else InputError (with a suggestion).
  YamlSection(std::string file, YAML::Node node, std::string where, std::vector<std::string> allowed);

  bool has(const std::string& key) const;
  double number(const std::string& key) const;
  double number_or(const std::string& key, double fallback) const;
  int integer_or(const std::string& key, int fallback) const;
  /// A number in a range, else an InputError naming the key, the range and the value: "'beam.length_m'
  /// must be a positive number (> 0), not '-0.4'". An infinite bound is no bound; an open end excludes it.
  double number_in(const std::string& key, double lo, double hi, bool lo_open = false, bool hi_open = false) const;
  double positive(const std::string& key) const { return number_in(key, 0.0, kInf, true); }
  double positive_or(const std::string& key, double fallback) const;
  double non_negative(const std::string& key) const { return number_in(key, 0.0, kInf); }
  double non_negative_or(const std::string& key, double fallback) const;
  /// A whole number in [lo, hi] (hi = INT_MAX: no upper bound), or the fallback when absent.
  int integer_in_or(const std::string& key, int lo, int hi, int fallback) const;
  std::string text(const std::string& key) const;
  std::string text_or(const std::string& key, const std::string& fallback) const;
  bool boolean_or(const std::string& key, bool fallback) const;
  /// A sequence of exactly n numbers.
  Eigen::VectorXd numbers(const std::string& key, int n) const;
  Eigen::Vector2d vector2_or(const std::string& key, const Eigen::Vector2d& fallback) const;
  YamlSection section(const std::string& key, std::vector<std::string> allowed) const;
  std::optional<YamlSection> optional_section(const std::string& key, std::vector<std::string> allowed) const;

  /// An InputError at `key`'s line (or the section's).
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  const std::string& file() const { return file_; }
  const YAML::Node& node() const { return node_; }
  /// `key`'s 1-based line (or the section's).
  int line_of(const std::string& key) const;

 private:
  std::string qualified(const std::string& key) const { return where_.empty() ? key : where_ + "." + key; }
  YAML::Node get(const std::string& key) const;

  std::string file_;
  YAML::Node node_;
  std::string where_;
};

}  // namespace flexid::app
