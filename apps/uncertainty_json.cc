#include "uncertainty_json.h"

#include <cmath>
#include <cstdio>

namespace flexid::app {

namespace {
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

void add_uncertainty(const identify::UncertaintyBudget& b, nlohmann::json* j) {
  if (b.empty()) return;
  const Eigen::VectorXd total = b.total();
  nlohmann::json u = nlohmann::json::object();
  for (size_t p = 0; p < b.parameters.size(); ++p) {
    const int i = static_cast<int>(p);
    nlohmann::json comps = nlohmann::json::array();
    for (size_t c = 0; c < b.components.size(); ++c) {
      const identify::UncertaintyComponent& k = b.components[c];
      nlohmann::json e = {{"name", k.name}, {"kind", k.kind}, {"std", number(std::abs(k.std[i]))},
                          {"share", number(b.share(c, i, total))}, {"description", k.description}};
      if (k.kind == "B") {
        e["input_value"] = number(k.input_value);
        e["input_std"] = number(k.input_std);
        e["input_unit"] = k.input_unit;
        e["default"] = k.defaulted;
        if (k.defaulted) e["default_rule"] = k.rule;
      }
      comps.push_back(e);
    }
    nlohmann::json entry = {{"total", number(total[i])}, {"components", comps}};
    if (b.white_noise_std.size() == total.size()) entry["white_noise_std"] = number(b.white_noise_std[i]);
    u[b.parameters[p]] = entry;
  }
  (*j)["uncertainty"] = u;
  (*j)["uncertainty_method"] = {
      {"total", "root-sum-square of independent components (GUM); *_std_* is this total"},
      {"statistical",
       "Newey-West (Bartlett kernel) covariance of the least-squares estimates, each residual series' AR(1) part "
       "moved into the Jacobian first"},
      {"bandwidth_samples", b.bandwidth},
      {"not_included", b.not_included}};
}

std::string with_uncertainty(double value, double total, double scale, const char* unit) {
  char buf[96];
  if (!(total > 0) || !std::isfinite(total)) {
    std::snprintf(buf, sizeof buf, "%.6g %s", value / scale, unit);
    return buf;
  }
  // Two significant digits of the uncertainty, the value to the same decimal.
  const int decimals = std::max(0, 1 - static_cast<int>(std::floor(std::log10(total / scale))));
  std::snprintf(buf, sizeof buf, "%.*f +- %.*f %s", decimals, value / scale, decimals, total / scale, unit);
  return buf;
}

}  // namespace flexid::app
