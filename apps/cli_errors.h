// The one line apps/main.cc prints for a command-line mistake (exit 2): an unknown verb or option
// with the nearest known name (apps/edit_distance.h), a value out of range, a missing argument.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace flexid::app {

/// "flexid: unknown verb 'simulat' (did you mean 'simulate'? verbs: simulate track ...)".
std::string unknown_verb_line(const std::string& word, const std::vector<std::string>& verbs);

/// The line for CLI11's error `e` in parsing `app` (the main app), named after the verb that was
/// parsed ("flexid track: ..."). An unknown option of that verb is reported first, whatever CLI11
/// raised (it may have taken the option's value as an argument or missed a required option):
/// "flexid track: unknown option '--fsp' (did you mean '--fps'?)", or the verb's options when no
/// name is near. A value refused by a validator (apps/option_checks.h) is "flexid track: --fps:
/// must be a positive number (> 0), not '0'"; anything else ends with "(see flexid VERB --help)".
std::string parse_error_line(const CLI::App& app, const CLI::ParseError& e);

}  // namespace flexid::app
