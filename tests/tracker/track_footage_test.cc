// The tracking loop as a library call: image folders written here with analytic target paths.
#include "flexid/tracker/track_footage.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "../cli_fixture.h"
#include "test_scene.h"

namespace fs = std::filesystem;

namespace flexid::tracker {
namespace {

using flexid::testing::Outcome;
using flexid::testing::lines;
using flexid::testing::read_csv;

class TrackFootage : public testing::CliTest {
 protected:
  TrackFootage() : CliTest("flexid_track_footage") {}
  // 16 frames of 200 x 90: target 1 moves along u by 0.3 px per frame, target 2 along v by 0.2 px
  // and is covered in frames 5-10; `bad_frame` >= 0 is written as bytes no decoder reads, `odd_frame`
  // >= 0 as an image of another size (damage that ends the footage).
  std::string two_targets(int bad_frame = -1, int odd_frame = -1) const {
    cv::RNG rng(3);
    fs::create_directories(p("f"));
    for (int i = 0; i < 16; ++i) {
      const std::string file = p("f/" + std::to_string(i) + ".png");
      if (i == bad_frame) {
        std::ofstream(file) << "not an image";
        continue;
      }
      if (i == odd_frame) {
        cv::imwrite(file, cv::Mat(40, 40, CV_8U, cv::Scalar(120)));
        continue;
      }
      test::Scene s(200, 90, 120.0);
      s.disk_ring({40.0 + 0.3 * i, 45.0}, {});
      s.disk_ring({150.0, 40.0 + 0.2 * i}, {});
      if (i >= 5 && i <= 10) s.square({150.0, 40.0 + 0.2 * i}, 12.0, 120.0);
      cv::imwrite(file, test::expose(s.image(), {}, 1.0, rng));
    }
    std::ofstream(p("f/fps")) << "500\n";
    return p("f");
  }
};

// Positions to 0.05 px (the renderer's targets with noise sigma 1 grey level: the tracker's
// centres are good to ~0.01-0.02 px; docs/tracker.md "Accuracy").
TEST_F(TrackFootage, FollowsTwoTargetsAndSummarisesTheLostRun) {
  TrackingOptions o;
  o.detect.count = 2;
  o.validate();
  std::vector<std::pair<long, long>> calls;
  const Track t = track_footage(two_targets(), {}, o, [&](long f, long n) { calls.emplace_back(f, n); });
  ASSERT_EQ(t.rows.size(), 16u);
  EXPECT_EQ(t.target_count(), 2);
  EXPECT_EQ(t.fps, 500.0);
  EXPECT_EQ(t.info.fps_source, "fps file");
  EXPECT_TRUE(t.damage.empty());
  ASSERT_EQ(calls.size(), 16u);
  EXPECT_EQ(calls.back(), std::make_pair(16L, 16L));
  for (int i = 0; i < 16; ++i) {
    const auto& r = t.rows[static_cast<size_t>(i)];
    ASSERT_TRUE(r[0].found) << i;
    EXPECT_NEAR(r[0].uv.x, 40.0 + 0.3 * i, 0.05) << i;
    EXPECT_NEAR(r[0].uv.y, 45.0, 0.05) << i;
    EXPECT_EQ(r[1].found, i < 5 || i > 10) << i;
    if (r[1].found) {
      EXPECT_NEAR(r[1].uv.y, 40.0 + 0.2 * i, 0.05) << i;
    }
  }
  const TargetSummary s = t.summary(1);
  EXPECT_EQ(s.found, 10);
  ASSERT_EQ(s.lost_runs.size(), 1u);
  EXPECT_EQ(s.lost_runs[0], std::make_pair(5L, 10L));
  EXPECT_GT(s.lowest_quality, 0.9);
  EXPECT_EQ(s.below_0_9, 0);
  const std::string report = t.brief_report("> ");
  EXPECT_EQ(report.rfind("> 16 frames at 500 fps (fps file), image folder\n", 0), 0u) << report;
  EXPECT_NE(report.find("\n> target 2: found in 10 of 16 frames, lowest quality "), std::string::npos) << report;
  EXPECT_NE(report.find("; lost in frames 5-10"), std::string::npos) << report;
  EXPECT_NE(report.back(), '\n');
}

/// An image that does not decode is a lost frame for every target, counted in the summary, and the
/// track goes on; an unreadable first frame too (the targets are found in the first one that reads).
TEST_F(TrackFootage, UnreadableFramesAreLostAndTheTrackGoesOn) {
  for (int bad : {12, 0}) {
    fs::remove_all(p("f"));
    TrackingOptions o;
    o.detect.count = 2;
    const Track t = track_footage(two_targets(bad), {}, o);
    ASSERT_EQ(t.rows.size(), 16u);
    EXPECT_TRUE(t.damage.empty());
    EXPECT_EQ(t.unreadable, std::vector<long>{bad});
    for (int i = 0; i < 16; ++i) {
      EXPECT_EQ(t.rows[static_cast<size_t>(i)][0].found, i != bad) << i;
      EXPECT_EQ(t.rows[static_cast<size_t>(i)][0].quality, i == bad ? 0.0 : t.rows[static_cast<size_t>(i)][0].quality);
      if (i != bad) {
        EXPECT_NEAR(t.rows[static_cast<size_t>(i)][0].uv.x, 40.0 + 0.3 * i, 0.05) << i;
      }
    }
    EXPECT_EQ(t.summary(0).found, 15);
    EXPECT_EQ(t.summary(0).lost_runs, (std::vector<std::pair<long, long>>{{bad, bad}}));
    const std::string report = t.brief_report();
    EXPECT_NE(report.find("1 frame(s) cannot be read (lost): " + std::to_string(bad)), std::string::npos) << report;
  }
}

TEST_F(TrackFootage, DamageThrowsUnlessPartialThenKeepsTheFramesBefore) {
  const std::string f = two_targets(-1, 12);
  TrackingOptions o;
  try {
    track_footage(f, {}, o);
    ADD_FAILURE() << "no error";
  } catch (const FootageError& e) {
    EXPECT_EQ(e.frames_read(), 12);
    EXPECT_NE(std::string(e.what()).find("12.png"), std::string::npos) << e.what();
  }
  o.partial = true;
  const Track t = track_footage(f, {}, o);
  EXPECT_EQ(t.rows.size(), 12u);
  EXPECT_NE(t.damage.find("differs in size"), std::string::npos) << t.damage;
}

TEST_F(TrackFootage, TargetsNotFoundAndBadOptionsAreErrors) {
  const std::string f = two_targets();
  TrackingOptions o;
  o.detect.count = 3;
  try {
    track_footage(f, {}, o);
    ADD_FAILURE() << "no error";
  } catch (const TrackingError& e) {
    EXPECT_EQ(e.reason(), TrackingError::Reason::targets_not_found);
    EXPECT_EQ(e.found(), 2);
    EXPECT_EQ(e.wanted(), 3);
    EXPECT_STREQ(e.what(), "found 2 of 3 circular targets in the first frame");
  }
  FootageOptions fo;
  fo.fps_override = 250.0;
  o.detect.count = 1;
  o.detect.seeds = {{40.0, 45.0}};
  o.method = TrackingMethod::patch;
  const Track t = track_footage(f, fo, o);
  EXPECT_EQ(t.fps, 250.0);
  EXPECT_EQ(t.info.fps_source, "--fps");
  EXPECT_NEAR(t.rows[15][0].uv.x, 44.5, 0.05);

  const auto bad = [&](const TrackingOptions& x) { EXPECT_THROW(track_footage(f, {}, x), std::invalid_argument); };
  TrackingOptions b;
  b.detect.count = 0;
  bad(b);
  b = {};
  b.method = TrackingMethod::patch;  // no seeds
  bad(b);
  b.detect.seeds = {{40, 45}};
  b.patch_px = 3;
  bad(b);
  b = {};
  b.detect.seeds = {{40, 45}, {150, 40}};
  b.detect.count = 3;
  bad(b);
  b = {};
  b.tracker.min_quality = 1.0;
  bad(b);
  EXPECT_THROW(track_footage(p("nothing"), {}, TrackingOptions{}), FootageError);
}

}  // namespace
}  // namespace flexid::tracker
