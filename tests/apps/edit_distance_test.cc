// The Levenshtein distance against values counted by hand, and the nearest-name rule of the hints.
#include "edit_distance.h"

#include <gtest/gtest.h>

namespace flexid::app {
namespace {

TEST(EditDistance, CountsInsertionsDeletionsSubstitutions) {
  // Reference: the textbook examples (kitten -> sitting: k->s, e->i, +g).
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("flaw", "lawn"), 2u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("same", "same"), 0u);
  // A transposition is two edits in Levenshtein's distance.
  EXPECT_EQ(edit_distance("--fsp", "--fps"), 2u);
  EXPECT_EQ(edit_distance("u_pix", "u_px"), 1u);
  EXPECT_EQ(edit_distance("simulat", "simulate"), 1u);
}

TEST(EditDistance, NearestNameWithinTwoEdits) {
  const std::vector<std::string> options = {"--help", "--calibration", "--fps", "--output", "-o"};
  EXPECT_EQ(nearest_name("--fsp", options), "--fps");
  EXPECT_EQ(nearest_name("--calibraton", options), "--calibration");
  EXPECT_EQ(nearest_name("--signal", options), "");  // nothing near
  EXPECT_EQ(nearest_name("-x", options), "");        // one letter: "-o" is as far as any letter
  EXPECT_EQ(nearest_name("--fps", options), "");     // a known name is not its own suggestion
  EXPECT_EQ(nearest_name("lenght_m", {"length_m", "width_m"}, 3), "length_m");
  // Ties go to the first name listed.
  EXPECT_EQ(nearest_name("ab", {"ax", "xb"}), "ax");
}

TEST(EditDistance, JoinNames) {
  EXPECT_EQ(join_names({"a", "b", "c"}), "a, b, c");
  EXPECT_EQ(join_names({"-o", "--output"}, "/"), "-o/--output");
  EXPECT_EQ(join_names({}), "");
}

}  // namespace
}  // namespace flexid::app
