// Where each of a fit's unknowns sits in the parameter vector, its internal unit, and its Jet part.
// Internal to identify.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "flexid/ancf/parameters.h"
#include "flexid/ancf/scalar.h"
#include "flexid/identify/fit_unknowns.h"

namespace flexid::identify::detail {

/// The Jets are seeded with this instead of 1: the integrator's Newton test applies its absolute
/// tolerance to every part, and derivatives of the marker path (of the order of metres per unit)
/// would otherwise need more iterations than the values; the parts are divided by it afterwards.
constexpr double kSeed = 1.0e-2;
constexpr int kMaxSlots = 4;  ///< simulated unknowns at most (E, alpha, beta, tip mass)

struct Layout {
  std::vector<FitUnknown> unknowns;  ///< parameter vector order
  int n = 0;
  std::array<int, 8> column{};       ///< by FitUnknown: its index, or -1
  std::vector<int> column_of_slot;   ///< the unknown of Jet part k (the simulated unknowns in order)
  std::array<int, 8> slot{};         ///< by FitUnknown: its Jet part, or -1
  int slots() const { return static_cast<int>(column_of_slot.size()); }
  int at(FitUnknown u) const { return column[static_cast<int>(u)]; }
  int slot_of(FitUnknown u) const { return slot[static_cast<int>(u)]; }
  bool has(FitUnknown u) const { return at(u) >= 0; }
};

Layout make_layout(const FitOptions& options);

/// SI value = internal value * unit, per column: E and the tip mass as factors of their start values
/// (youngs_modulus_pa, tip_mass_kg), beta in ms.
Eigen::VectorXd internal_units(const Layout& L, double youngs_modulus_pa, double tip_mass_kg);

/// The simulation's parameters at the internal unknowns x; for a Jet T, part k + 1 is seeded with
/// kSeed (in internal units) for the simulated unknown of slot k. `nominal` gives what is not fitted.
template <typename T>
ancf::Parameters<T> simulation_parameters(const Layout& L, const double* x, const ancf::Parameters<double>& nominal) {
  auto value = [&](FitUnknown u, double fixed) { return L.has(u) ? x[L.at(u)] : fixed; };
  ancf::Parameters<T> p;
  p.stiffness_factor = T(value(FitUnknown::kYoungsModulus, 1.0));
  p.alpha_per_s = T(value(FitUnknown::kAlpha, nominal.alpha_per_s));
  p.beta_s = T(L.has(FitUnknown::kBeta) ? 1.0e-3 * x[L.at(FitUnknown::kBeta)] : nominal.beta_s);
  p.tip_mass_factor = T(value(FitUnknown::kTipMass, 1.0));
  if constexpr (!ancf::kIsPlainScalar<T>) {
    auto seed = [&](T& target, FitUnknown u, double unit) {
      if (L.slot_of(u) >= 0) target.v[L.slot_of(u)] = unit * kSeed;
    };
    seed(p.stiffness_factor, FitUnknown::kYoungsModulus, 1.0);
    seed(p.alpha_per_s, FitUnknown::kAlpha, 1.0);
    seed(p.beta_s, FitUnknown::kBeta, 1.0e-3);
    seed(p.tip_mass_factor, FitUnknown::kTipMass, 1.0);
  }
  return p;
}

}  // namespace flexid::identify::detail
