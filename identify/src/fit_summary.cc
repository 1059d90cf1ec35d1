#include "flexid/identify/fit_summary.h"

#include <sstream>

namespace flexid::identify {

const FitParameter* FitSummary::find(const std::string& name) const {
  for (const FitParameter& p : parameters)
    if (p.name == name) return &p;
  return nullptr;
}

std::string FitSummary::brief_report() const {
  std::ostringstream s;
  s.precision(6);
  s << "fit of the " << model << " (" << observation << ", " << dimensions << " coordinates per frame) "
    << (converged ? "converged" : "NOT converged") << " (" << termination << "), " << iterations << " iterations, "
    << residuals << " residuals, rms " << rms_residual_m << " m\n";
  for (const FitParameter& p : parameters)
    s << "  " << p.name << ": start " << p.start << ", initial " << p.initial << ", fitted " << p.value << " +- "
      << p.std << "\n";
  s << "  correlation(E, alpha) " << correlation_e_alpha << ", reciprocal condition " << reciprocal_condition << "\n";
  s << "  simulations: " << double_simulations << " double, " << jet_simulations << " jet, " << failed_simulations
    << " failed; " << seconds_estimates << " s estimates + " << seconds_least_squares << " s least squares = "
    << seconds_total << " s";
  for (const Warning& w : warnings) s << "\n  " << severity_name(w.severity) << ": " << w.text;
  return s.str();
}

}  // namespace flexid::identify
