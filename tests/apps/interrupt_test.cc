// Interrupted runs and full disks: `flexid run` on a bundled sample, SIGINT (or SIGTERM) once the
// track stage's file is there: exit 130 (143), track.csv whole, no temporary file left. A file-size
// limit (RLIMIT_FSIZE in the child) makes the write fail: one line, exit 2, no partial file.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "../cli_fixture.h"

namespace flexid::app {
namespace {

using flexid::testing::CliTest;
namespace fs = std::filesystem;

class Interrupt : public CliTest {
 protected:
  Interrupt() : CliTest("flexid_interrupt") {}
  std::string sample(const std::string& file) const { return std::string(FLEXID_SOURCE_DIR) + "/videos/small_release/" + file; }

  // `flexid ARGS...` in a child with its stderr in stderr.txt; RLIMIT_FSIZE = fsize bytes when > 0.
  pid_t spawn(std::vector<std::string> args, rlim_t fsize = 0) const {
    const std::string err = p("stderr.txt");
    const pid_t pid = ::fork();
    if (pid == 0) {
      if (fsize > 0) {
        const rlimit r{fsize, fsize};
        ::setrlimit(RLIMIT_FSIZE, &r);
      }
      std::freopen(err.c_str(), "w", stderr);
      std::freopen("/dev/null", "w", stdout);
      std::vector<char*> argv{const_cast<char*>(FLEXID_BINARY)};
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(FLEXID_BINARY, argv.data());
      ::_exit(127);
    }
    return pid;
  }
  std::vector<std::string> temporaries(const fs::path& dir) const {
    std::vector<std::string> t;
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.path().filename().string().find(".tmp-") != std::string::npos) t.push_back(e.path().string());
    return t;
  }
  // Runs the bundled sample, sends `sig` as soon as track.csv is in place, and checks what is left.
  void interrupt_after_track(int sig) {
    const fs::path out = dir_ / "out";
    const pid_t pid = spawn({"run", sample("small_release.avi"), "--experiment", sample("experiment.yaml"), "--calibration",
                             sample("calibration.yaml"), "--out", out.string()});
    ASSERT_GT(pid, 0);
    // Polled (not timed): identify, fit and report take seconds after the track, so the signal comes
    // during them; the 60 s bound only ends a test whose child never writes the track.
    for (int i = 0; i < 60000 && !fs::exists(out / "track.csv"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ASSERT_TRUE(fs::exists(out / "track.csv"));
    ::kill(pid, sig);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << flexid::testing::slurp(p("stderr.txt"));
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig) << flexid::testing::slurp(p("stderr.txt"));
    // The whole track: its header and one row per frame of the sample, 1000 at 200 fps (videos/README.md).
    const auto rows = flexid::testing::read_csv((out / "track.csv").string());
    ASSERT_FALSE(rows.empty());
    EXPECT_EQ(rows.front().front(), "frame");
    EXPECT_EQ(rows.size(), 1001u);
    EXPECT_EQ(rows.back().size(), rows.front().size());
    EXPECT_TRUE(temporaries(out).empty()) << temporaries(out).front();
    EXPECT_FALSE(fs::exists(out / "report.html"));  // the last stage never finished
    EXPECT_NE(flexid::testing::slurp(p("stderr.txt")).find(sig == SIGINT ? "interrupted (SIGINT)" : "terminated (SIGTERM)"),
              std::string::npos);
  }
};

TEST_F(Interrupt, SigintAfterTheTrackKeepsItAndRemovesTemporaries) { interrupt_after_track(SIGINT); }

TEST_F(Interrupt, SigtermAfterTheTrackKeepsItAndRemovesTemporaries) { interrupt_after_track(SIGTERM); }

// simulate's CSV of the bundled 5 s experiment is ~5000 rows, far over a 4 kB file-size limit.
TEST_F(Interrupt, FileSizeLimitFailsTheWriteCleanly) {
  int status = 0;
  ::waitpid(spawn({"simulate", sample("experiment.yaml"), "-o", p("sim.csv")}, 4096), &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string err = flexid::testing::slurp(p("stderr.txt"));
  EXPECT_NE(err.find(p("sim.csv") + ": write failed: File too large; nothing was written"), std::string::npos) << err;
  EXPECT_EQ(flexid::testing::lines(err), 1) << err;
  EXPECT_FALSE(fs::exists(p("sim.csv")));
  EXPECT_TRUE(temporaries(dir_).empty());
}

}  // namespace
}  // namespace flexid::app
