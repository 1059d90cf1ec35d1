// The Levenshtein distance between two words, and the nearest of a list of names: the "did you
// mean" of every error that names something unknown (a YAML key, a CSV column, an option, a verb).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace flexid::app {

/// The fewest single-character insertions, deletions and substitutions that turn a into b.
size_t edit_distance(const std::string& a, const std::string& b);

/// The name of `names` nearest to `word` when at most `max_distance` edits away and fewer edits
/// than `word` has characters (so that "x" does not suggest "o"); "" when none is. Ties: the first.
std::string nearest_name(const std::string& word, const std::vector<std::string>& names, size_t max_distance = 2);

/// The names separated by ", " ("a, b, c").
std::string join_names(const std::vector<std::string>& names, const std::string& separator = ", ");

}  // namespace flexid::app
