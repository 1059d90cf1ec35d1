// The suggested mesh: each element count times sqrt(ratio), rounded up (an error falling as h^2).
#include "flexid/identify/finer_mesh.h"

#include <gtest/gtest.h>

namespace flexid::identify {
namespace {

TEST(FinerMesh, ScalesEachCountBySqrtOfTheRatioRoundedUp) {
  ancf::CantileverSpec beam;
  beam.elements = 8;
  EXPECT_EQ(finer_mesh(beam, 4.0), "16 elements");
  EXPECT_EQ(finer_mesh(beam, 2.0), "12 elements");  // 8 sqrt(2) = 11.3
  EXPECT_EQ(finer_mesh(beam, 1.0), "8 elements");
  ancf::PlateSpec plate;
  plate.elements_x = 4;
  plate.elements_y = 2;
  EXPECT_EQ(finer_mesh(plate, 9.0), "12 x 6 elements");
  EXPECT_EQ(finer_mesh(plate, 5.0), "9 x 5 elements");  // 4 sqrt(5) = 8.9, 2 sqrt(5) = 4.5
}

}  // namespace
}  // namespace flexid::identify
