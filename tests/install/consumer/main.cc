// Uses one public header of each installed library; prints the first bare-cantilever root.
#include <cstdio>

#include "flexid/ancf/cantilever_model.h"
#include "flexid/identify/cantilever_frequency.h"
#include "flexid/tracker/calibration.h"

int main() {
  flexid::ancf::CantileverSpec s;
  s.length_m = 0.4;
  s.section = flexid::ancf::CrossSection::circle(1e-3);
  s.density_kg_m3 = 7850;
  s.youngs_modulus_pa = 2e11;
  const flexid::ancf::CantileverModel model(s);
  const flexid::tracker::PlanarCalibration cal{{0, 0}, 1e-3, 0};
  const double lambda = flexid::identify::cantilever_frequency_parameters(0, 0, 1)[0];
  std::printf("%d dofs, %.6f, %.3f\n", model.num_dofs(), lambda, cal.world_to_pixel({0.1, 0}).x);
  return (model.num_dofs() == 32 && lambda > 1.875 && lambda < 1.876) ? 0 : 1;
}
