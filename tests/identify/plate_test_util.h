// Synthetic 3D tracks of the paper's plate for the plate fit's tests: ancf's plate simulation with
// known parameters (double), sampled at frame times on the simulator's step grid (no
// interpolation), plus seeded Gaussian noise on x, y and z.
#pragma once

#include <cmath>
#include <random>
#include <stdexcept>

#include "flexid/ancf/experiments.h"
#include "flexid/ancf/simulate.h"
#include "flexid/identify/fit.h"

namespace flexid::identify::testing {

/// The paper's plate (400 x 204 x 0.4 mm steel, E = 200 GPa, nu = 0.3, 400 g at the centre of the
/// free edge, gravity), released from the equilibrium under gravity and an extra tip force
/// (0, -0.5, 0.05) N (videos/plate/plate.yaml), alpha = 0.05 /s; a coarse mesh and a 2 ms step
/// keep the tests cheap (truth and fit use the same settings, so this is no model error).
inline ancf::PlateExperiment paper_plate(int nx = 2, int ny = 1, double step_s = 2e-3) {
  ancf::PlateExperiment ex;
  ancf::PlateSpec& p = ex.structure;
  p.length_m = 0.400;
  p.width_m = 0.204;
  p.thickness_m = 0.0004;
  p.density_kg_m3 = 7850;
  p.material = ancf::PlateMaterial::isotropic(2.0e11, 0.3);
  p.elements_x = nx;
  p.elements_y = ny;
  ancf::PlateTipBodySpec tip;
  tip.mass_kg = 0.400;
  p.tip_body = tip;
  p.gravity_m_s2 = Eigen::Vector3d(0.0, -9.81, 0.0);
  p.damping.alpha_per_s = 0.05;
  ex.initial.shape = ancf::InitialShape::kStaticTipForce;
  ex.initial.tip_force_n = Eigen::Vector3d(0.0, -0.5, 0.05);
  ex.simulation.integrator.step_s = step_s;
  ex.simulation.duration_s = 1.0;
  return ex;
}

/// Frames k / fps for k = 0 .. duration * fps (frame times must lie on the step grid), the marker
/// simulated with the experiment's own parameters, plus N(0, noise^2) on x, y and z; with_z false
/// leaves z_m empty (a 2D track).
inline MeasuredPath synthetic_plate_track(const ancf::PlateExperiment& truth, double fps, double duration_s,
                                          double noise_m, unsigned seed, bool with_z = true) {
  ancf::PlateExperiment ex = truth;
  const double h = ex.simulation.integrator.step_s;
  ex.simulation.duration_s = duration_s + 2 * h;
  const ancf::MarkerPath<double, 3> path = ancf::simulate_marker(ex);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_m);
  MeasuredPath m;
  const int frames = static_cast<int>(std::floor(duration_s * fps + 1e-9)) + 1;
  for (int k = 0; k < frames; ++k) {
    const double t = k / fps;
    const double steps = t / h;
    const long i = std::lround(steps);
    if (std::abs(steps - static_cast<double>(i)) > 1e-6) throw std::logic_error("frame time off the step grid");
    const Eigen::Vector3d p = path.position_m[static_cast<size_t>(i)];
    m.t_s.push_back(t);
    m.x_m.push_back(p.x() + noise(rng));
    m.y_m.push_back(p.y() + noise(rng));
    const double z = p.z() + noise(rng);
    if (with_z) m.z_m.push_back(z);
  }
  return m;
}

}  // namespace flexid::identify::testing
