// TRACK.csv reading: gaps kept as NaN and left out of the samples, bad cells named by line and column.
#include "track_csv.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "input_error.h"

namespace flexid::app {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / (name + std::to_string(::getpid()) + ".csv");
  std::ofstream(p) << text;
  return p.string();
}

TEST(TrackCsv, GapsAreNotSamples) {
  const std::string f = write("trk", "frame,t_s,u_px,v_px,x_m,y_m,quality\n0,0.0,1,2,0.1,0.2,1\n1,0.01,,,,,0\n2,0.02,1,2,0.1,0.3,0.9\n");
  const TrackTable t = read_track_csv(f);
  EXPECT_EQ(t.rows(), 3u);
  EXPECT_TRUE(std::isnan(t.column("y_m")[1]));
  const Samples s = valid_samples(t, "y_m");
  ASSERT_EQ(s.value.size(), 2u);
  EXPECT_EQ(s.frame[1], 2);
  EXPECT_DOUBLE_EQ(s.value[1], 0.3);
  EXPECT_EQ(s.skipped_frames, 1u);
  std::filesystem::remove(f);
}

// A frame flagged repeated is a missing sample (its position repeats the frame before); any value
// but 0, 1 or empty there is an error naming the line.
TEST(TrackCsv, RepeatedFramesAreNotSamples) {
  std::istringstream in("frame,t_s,u_px,v_px,x_m,y_m,quality,repeated\n0,0,1,2,,,1,0\n1,0.01,3,2,,,1,0\n2,0.02,3,2,,,1,1\n3,0.03,7,2,,,1,0\n");
  const TrackTable t = parse_track_csv(in, "r.csv");
  const Samples s = valid_samples(t, "u_px");
  ASSERT_EQ(s.frame.size(), 3u);
  EXPECT_EQ(s.frame[2], 3);
  EXPECT_DOUBLE_EQ(s.value[2], 7.0);
  EXPECT_EQ(s.skipped_frames, 1u);
  EXPECT_EQ(s.repeated_frames, 1u);
  EXPECT_FALSE(t.repeated(1));
  EXPECT_TRUE(t.repeated(2));
  std::istringstream bad("frame,t_s,u_px,quality,repeated\n0,0,1,1,0\n1,0.01,3,1,2\n");
  try {
    parse_track_csv(bad, "r.csv");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("r.csv:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("repeated must be 0 or 1"), std::string::npos) << e.what();
  }
}

TEST(TrackCsv, NanCellIsAnErrorNamingLineAndColumn) {
  const std::string f = write("nan", "frame,t_s,u_px,v_px,x_m,y_m,quality\n0,0.0,1,2,0.1,0.2,1\n1,0.01,1,2,0.1,nan,1\n");
  try {
    read_track_csv(f);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(":3:"), std::string::npos) << m;
    EXPECT_NE(m.find("y_m"), std::string::npos) << m;
  }
  std::filesystem::remove(f);
}

TEST(TrackCsv, MissingColumnAndRaggedRows) {
  std::string f = write("nocol", "frame,t_s,u_px\n0,0,1\n");
  EXPECT_THROW(read_track_csv(f), InputError);
  std::filesystem::remove(f);
  f = write("ragged", "frame,t_s,y_m,quality\n0,0,1,1\n1,0.1,1\n");
  EXPECT_THROW(read_track_csv(f), InputError);
  std::filesystem::remove(f);
  f = write("noy", "frame,t_s,quality\n0,0,1\n");
  EXPECT_THROW(valid_samples(read_track_csv(f), "y_m"), InputError);
  std::filesystem::remove(f);
}

TEST(TrackCsv, MissingColumnNamesTheNearestAndTheHeader) {
  EXPECT_EQ(missing_column_message("u_pix", {"frame", "t_s", "u_px", "v_px", "quality"}),
            "no column 'u_pix' (did you mean 'u_px'?); the header has frame, t_s, u_px, v_px, quality");
  EXPECT_EQ(missing_column_message("height", {"frame", "t_s", "quality"}),
            "no column 'height'; the header has frame, t_s, quality");
}

TEST(TrackCsv, EmptyWorldColumnOfAPixelTrackIsAnUncalibratedTrack) {
  std::istringstream in("frame,t_s,u_px,v_px,x_m,y_m,quality\n0,0.0,1,2,,,1\n1,0.01,1,3,,,1\n");
  const TrackTable t = parse_track_csv(in, "t.csv");
  EXPECT_TRUE(t.has_values("v_px"));
  EXPECT_FALSE(t.has_values("y_m"));
  EXPECT_FALSE(t.has_values("z_m"));
  EXPECT_EQ(no_samples_message(t, "y_m"),
            "'y_m' is empty in every frame: the track has no calibration; analyse the pixels with --signal v_px (v is "
            "the vertical image axis, the analogue of y), or track again with `flexid track --calibration CAL.yaml`");
  // Quality 0 everywhere is not a missing calibration.
  std::istringstream lost("frame,t_s,u_px,v_px,x_m,y_m,quality\n0,0.0,,,,,0\n");
  EXPECT_EQ(no_samples_message(parse_track_csv(lost, "t.csv"), "y_m"),
            "no valid samples of 'y_m' (every frame has quality 0 or an empty cell)");
}

}  // namespace
}  // namespace flexid::app
