// Shared by the suites that run the flexid binary: a fresh folder per test (kept with FLEXID_KEEP=1),
// the binary run with its stderr captured, and a plain CSV reader.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace flexid::testing {

struct Outcome {
  int code;
  std::string err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// The lines of a text (its newlines).
inline int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

/// Every row's cells (a trailing comma is an empty last cell).
inline std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> r;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) r.push_back(c);
    if (!line.empty() && line.back() == ',') r.push_back("");
    rows.push_back(r);
  }
  return rows;
}

/// A copy of a bundled sample's truth.yaml (`duration_s: 5.0`) at `out` with another duration.
inline std::filesystem::path with_duration(const std::filesystem::path& yaml, double duration_s,
                                           const std::filesystem::path& out) {
  std::string text = slurp(yaml);
  const std::string from = "duration_s: 5.0";
  const size_t at = text.find(from);
  if (at == std::string::npos) ADD_FAILURE() << yaml << " has no '" << from << "'";
  else text.replace(at, from.size(), "duration_s: " + std::to_string(duration_s));
  std::ofstream(out) << text;
  return out;
}

/// A test with its own folder under the system's temporary one, named after the suite's prefix, the
/// process and the test.
class CliTest : public ::testing::Test {
 protected:
  explicit CliTest(const std::string& prefix) : prefix_(prefix) {}
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           (prefix_ + "_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    if (!std::getenv("FLEXID_KEEP")) std::filesystem::remove_all(dir_);
  }
  std::string p(const std::string& name) const { return (dir_ / name).string(); }
  /// `flexid ARGS`, stdout discarded, stderr returned.
  Outcome run(const std::string& args) const {
    const std::string err = p("stderr.txt");
    const std::string cmd = std::string(FLEXID_BINARY) + " " + args + " 2>" + err + " >/dev/null";
    const int status = std::system(cmd.c_str());
    return {WEXITSTATUS(status), slurp(err)};
  }
  /// `flexid ARGS`, stdout kept, stderr into err.txt of the test's folder; the exit code.
  int run_to_err(const std::string& args) const {
    const std::string cmd = std::string(FLEXID_BINARY) + " " + args + " 2>" + p("err.txt");
    return WEXITSTATUS(std::system(cmd.c_str()));
  }
  std::filesystem::path dir_;

 private:
  std::string prefix_;
};

}  // namespace flexid::testing
