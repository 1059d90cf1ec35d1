// Validators for the verbs' numeric options (CLI11 `->check(...)`): a value outside its range is a
// parse error naming the option and the range, e.g. `--fps: must be a positive number (> 0), not '0'`
// (apps/main.cc prints it on one line, exit 2, before anything is read or written). Unlike CLI11's
// PositiveNumber and Range, NaN and infinity are refused too.
#pragma once

#include <initializer_list>

#include <CLI/CLI.hpp>

namespace flexid::app::check {

/// A finite number > 0.
CLI::Validator positive();
/// A finite number >= 0.
CLI::Validator non_negative();
/// Any finite number.
CLI::Validator finite();
/// A finite number between lo and hi; an open end excludes its bound ("in [0, 1)").
CLI::Validator number_in(double lo, double hi, bool lo_open = false, bool hi_open = false);
/// A whole number >= lo (and <= hi when given).
CLI::Validator whole_at_least(long long lo);
CLI::Validator whole_in(long long lo, long long hi);
/// One of the listed whole numbers ("8 or 16").
CLI::Validator one_of(std::initializer_list<long long> allowed);

}  // namespace flexid::app::check
