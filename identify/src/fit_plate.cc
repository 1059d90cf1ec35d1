// The plate's fit: fit_problem.h on ancf::simulate_plate_marker, residuals in x, y and (with z_m) z.
#include <stdexcept>

#include "fit_problem.h"
#include "flexid/ancf/plate_experiment.h"
#include "flexid/identify/fit.h"

namespace flexid::identify {

namespace {

/// The plate for fit_problem.h: 3D (x, y, z), ancf::simulate_plate_marker. Young's modulus is the
/// material's E11; the simulation's stiffness factor s multiplies the whole elastic energy (E11, E22
/// and the shear modulus E12 alike: Q^e(q; s) = s Q^e(q)), so a fitted s scales all three, which
/// keeps an isotropic plate isotropic (E12 = E / (2 (1 + nu))) and an orthotropic one's ratios.
struct PlateTraits {
  using Experiment = ancf::PlateExperiment;
  using Model = ancf::PlateModel;
  template <typename T>
  using Path = ancf::PlateMarkerPath<T>;
  static constexpr int kDim = 3;
  static constexpr const char* kName = "plate";
  static const ancf::PlateSpec& spec(const Experiment& ex) { return ex.plate; }
  template <typename T>
  static Path<T> simulate(const Model& model, const Experiment& ex, const ancf::Parameters<T>& p) {
    return ancf::simulate_plate_marker<T>(model, ex, p);
  }
  static double youngs_modulus(const Experiment& ex) { return ex.plate.material.E11_pa; }
  static void set_youngs_modulus(Experiment& ex, double e) {
    const double f = e / ex.plate.material.E11_pa;
    ex.plate.material.E11_pa = e;
    ex.plate.material.E22_pa *= f;
    ex.plate.material.E12_pa *= f;
  }
  static const ancf::RayleighDamping& damping(const Experiment& ex) { return ex.plate.damping; }
  static ancf::RayleighDamping& damping(Experiment& ex) { return ex.plate.damping; }
  static bool has_tip_body(const Experiment& ex) { return ex.plate.tip_body.has_value(); }
  static double tip_mass(const Experiment& ex) { return ex.plate.tip_body->mass_kg; }
  static void set_tip_mass(Experiment& ex, double m) { ex.plate.tip_body->mass_kg = m; }
  static void validate(const Experiment& ex) { ex.plate.validate(); }
};

}  // namespace

void fit_residuals(const ancf::PlateExperiment& experiment, const MeasuredPath& track, const FitOptions& options,
                   const Eigen::VectorXd& unknowns, Eigen::VectorXd* r, Eigen::MatrixXd* J) {
  detail::fit_residuals_impl<PlateTraits>(experiment, track, options, unknowns, r, J);
}

FitSummary fit_plate(const ancf::PlateExperiment& experiment, const MeasuredPath& track, const FitOptions& options) {
  return detail::fit_with_continuation<PlateTraits>(experiment, track, options);
}

}  // namespace flexid::identify
