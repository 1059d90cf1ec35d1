// The inputs the fuzzers (tests/fuzz) found, each fed to its reader in the normal suite: each must end
// in the reader's InputError naming the file (the line and what is wrong), never another exception.
#include <string>

#include <gtest/gtest.h>

#include "calibration_yaml.h"
#include "experiment_yaml.h"
#include "input_error.h"
#include "track_csv.h"

namespace flexid::app {
namespace {

std::string finding(const std::string& name) { return std::string(FLEXID_SOURCE_DIR) + "/tests/data/fuzz/" + name; }

template <class Read>
std::string refusal(Read read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

// A key that is itself a list or mapping ("? [a, b]" / "? {x: 1}"): yaml-cpp's "bad conversion" escaped.
TEST(FuzzFindings, ComplexYamlKeys) {
  const std::string cal = finding("calibration_complex_key.yaml");
  EXPECT_EQ(refusal([&] { read_calibration(cal); }), cal + ":2: a key at the top is a list or a mapping; keys are plain names");
  const std::string exp = finding("experiment_complex_key.yaml");
  EXPECT_EQ(refusal([&] { read_experiment_file(exp); }), exp + ":5: a key at the top is a list or a mapping; keys are plain names");
}

// A frame number beyond a long's range reached a cast to long (undefined behaviour); a fractional one
// named no frame. Frame numbers are whole numbers below 2^53, where a double holds every integer.
TEST(FuzzFindings, FrameNumbersAreWholeAndInRange) {
  for (const char* name : {"track_huge_frame.csv", "track_fractional_frame.csv"}) {
    const std::string csv = finding(name);
    EXPECT_EQ(refusal([&] { read_track_csv(csv); }), csv + ":2: frame must be a whole number from 0 to 2^53");
  }
}

}  // namespace
}  // namespace flexid::app
