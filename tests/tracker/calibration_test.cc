// The planar calibration of interface.md: the formula itself and the round trip.
#include "flexid/tracker/calibration.h"

#include <cmath>

#include <gtest/gtest.h>

namespace flexid::tracker {
namespace {

TEST(PlanarCalibration, FollowsInterfaceFormula) {
  PlanarCalibration c{{412.0, 96.5}, 5e-4, 0.0};
  // x = 0.1 m right of the origin: 200 px to the right; y = 0.05 m up: 100 px up (v decreases).
  const cv::Point2d p = c.world_to_pixel({0.1, 0.05});
  EXPECT_NEAR(p.x, 612.0, 1e-9);
  EXPECT_NEAR(p.y, -3.5, 1e-9);
  c.x_axis_deg = 90.0;  // world +x points up in the image
  const cv::Point2d q = c.world_to_pixel({0.1, 0.0});
  EXPECT_NEAR(q.x, 412.0, 1e-9);
  EXPECT_NEAR(q.y, 96.5 - 200.0, 1e-9);
}

TEST(PlanarCalibration, RoundTripToNanometres) {
  const PlanarCalibration c{{320.3, 240.7}, 3.7e-4, 23.5};
  for (double x : {-0.2, 0.0, 0.137, 0.4})
    for (double y : {-0.35, 0.0, 0.021}) {
      const cv::Point2d w = c.pixel_to_world(c.world_to_pixel({x, y}));
      EXPECT_NEAR(w.x, x, 1e-9);
      EXPECT_NEAR(w.y, y, 1e-9);
    }
}

}  // namespace
}  // namespace flexid::tracker
