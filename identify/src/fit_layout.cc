#include "fit_layout.h"

namespace flexid::identify::detail {

Layout make_layout(const FitOptions& o) {
  Layout L;
  L.column.fill(-1);
  L.slot.fill(-1);
  L.unknowns = fitted_unknowns(o);
  for (FitUnknown u : L.unknowns) {
    const int c = L.n++;
    L.column[static_cast<int>(u)] = c;
    if (fit_unknown_info(u).simulated) {
      L.slot[static_cast<int>(u)] = L.slots();
      L.column_of_slot.push_back(c);
    }
  }
  return L;
}

Eigen::VectorXd internal_units(const Layout& L, double youngs_modulus_pa, double tip_mass_kg) {
  Eigen::VectorXd unit = Eigen::VectorXd::Ones(L.n);
  for (FitUnknown u : L.unknowns) {
    const FitUnknownInfo& info = fit_unknown_info(u);
    if (info.scale == FitScale::kMilli) unit[L.at(u)] = 1.0e-3;
    if (info.scale == FitScale::kStartValue)
      unit[L.at(u)] = u == FitUnknown::kYoungsModulus ? youngs_modulus_pa : tip_mass_kg;
  }
  return unit;
}

}  // namespace flexid::identify::detail
