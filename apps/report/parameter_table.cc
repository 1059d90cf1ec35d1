// The report's tables: the stages, the parameters from identify and fit, and the run's facts.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "report/html_text.h"
#include "report/report_page.h"

namespace flexid::app::report {

using json = nlohmann::json;

std::string stage_table(const std::vector<StageStatus>& stages) {
  std::ostringstream st;
  st << "<table class=\"stages\"><thead><tr><th>stage</th><th>state</th><th>time</th><th>message</th></tr></thead><tbody>\n";
  for (const StageStatus& s : stages)
    st << "<tr class=\"" << (s.state == "ok" ? "ok" : s.state == "failed" ? "failed" : "notrun") << "\"><td>"
       << html_escape(s.name) << "</td><td>" << html_escape(s.state) << "</td><td>"
       << (s.seconds > 0 ? fmt(s.seconds, 3) + " s" : "") << "</td><td>" << html_escape(s.message) << "</td></tr>\n";
  st << "</tbody></table>\n";
  return st.str();
}

namespace {

struct Row {
  std::string name, unit;
  double scale, id_v, id_s, fit_v, fit_s;
  std::string truth_key;
};

std::vector<Row> parameter_rows(const ReportData& d) {
  const std::vector<Mode>& modes = d.modes;
  auto mode_val = [&](size_t k, double Mode::*m) { return k < modes.size() ? modes[k].*m : kNaN; };
  const json& id = d.id;
  const json& fit = d.fit;
  const json ray = id.is_object() && id.contains("rayleigh") ? id["rayleigh"] : json::object();
  auto num = json_number;
  return {
      {"E (Young's modulus)", "GPa", 1e-9, num(id, "youngs_modulus_pa"), num(id, "youngs_modulus_std_pa"),
       num(fit, "youngs_modulus_pa"), num(fit, "youngs_modulus_std_pa"), "youngs_modulus_pa"},
      {"&alpha; (Rayleigh, mass)", "1/s", 1.0, num(ray, "alpha_per_s"), num(ray, "alpha_std_per_s"),
       num(fit, "alpha_per_s"), num(fit, "alpha_std_per_s"), "alpha_per_s"},
      {"&beta; (Rayleigh, stiffness)", "s", 1.0, num(ray, "beta_s"), num(ray, "beta_std_s"), num(fit, "beta_s"),
       num(fit, "beta_std_s"), "beta_s"},
      {"f<sub>1</sub>", "Hz", 1.0, mode_val(0, &Mode::f), mode_val(0, &Mode::f_std), kNaN, kNaN, "f1_hz"},
      {"f<sub>2</sub>", "Hz", 1.0, mode_val(1, &Mode::f), mode_val(1, &Mode::f_std), kNaN, kNaN, "f2_hz"},
      {"&zeta;<sub>1</sub>", "", 1.0, mode_val(0, &Mode::zeta), mode_val(0, &Mode::zeta_std), kNaN, kNaN, "zeta1"},
      {"&zeta;<sub>2</sub>", "", 1.0, mode_val(1, &Mode::zeta), mode_val(1, &Mode::zeta_std), kNaN, kNaN, "zeta2"},
      {"time shift", "ms", 1e3, kNaN, kNaN, num(fit, "time_shift_s"), num(fit, "time_shift_std_s"), ""},
      {"residual RMS", "mm", 1e3, kNaN, kNaN, num(fit, "rms_residual_m"), kNaN, ""},
  };
}

std::string cell(double v, double s, double scale) {
  if (!std::isfinite(v)) return "<td>&ndash;</td>";
  std::string c = "<td>" + fmt(v * scale, 6);
  if (std::isfinite(s)) c += " &plusmn; " + fmt(s * scale, 2);
  return c + "</td>";
}

std::string facts(const ReportData& d, bool has_truth, const std::string& truth_source) {
  std::ostringstream facts;
  facts << "<ul class=\"facts\">";
  const json& fit = d.fit;
  if (fit.is_object() && !fit.empty()) {
    std::string term;
    if (fit.contains("converged") && fit["converged"].is_boolean())
      term = fit["converged"].get<bool>() ? "converged" : "did not converge";
    for (const char* k : {"termination", "message", "termination_type"})
      if (fit.contains(k) && fit[k].is_string()) term += (term.empty() ? "" : ": ") + fit[k].get<std::string>();
    if (fit.contains("iterations") && fit["iterations"].is_number())
      term += " after " + std::to_string(fit["iterations"].get<long>()) + " iterations";
    facts << "<li>Fit termination: " << html_escape(term.empty() ? "not reported" : term) << "</li>";
  }
  if (d.track) {
    const TrackStats& s = d.stats;
    facts << "<li>Tracking: " << s.frames << " frames, " << s.found << " found, " << s.frames - s.found << " lost ("
          << fmt(s.frames ? 100.0 * (s.frames - s.found) / s.frames : 0.0, 3) << " %), mean quality "
          << fmt(s.found ? s.quality_sum / s.found : kNaN, 3);
    if (std::isfinite(s.fps)) facts << ", " << fmt(s.fps, 6) << " frames/s";
    facts << "</li>";
  }
  if (has_truth && !truth_source.empty()) facts << "<li>True values: " << html_escape(truth_source) << "</li>";
  facts << "</ul>\n";
  return facts.str();
}

}  // namespace

std::string parameter_table(const ReportData& d, const std::map<std::string, double>& truth,
                            const std::string& truth_source) {
  const bool has_truth = !truth.empty();
  std::ostringstream tab;
  tab << "<table class=\"params\"><thead><tr><th>quantity</th><th>unit</th><th>identify</th><th>fit</th>"
      << (has_truth ? "<th>true</th><th>fit / true &minus; 1</th>" : "") << "</tr></thead><tbody>\n";
  for (const Row& r : parameter_rows(d)) {
    tab << "<tr><td>" << r.name << "</td><td>" << r.unit << "</td>" << cell(r.id_v, r.id_s, r.scale)
        << cell(r.fit_v, r.fit_s, r.scale);
    if (has_truth) {
      const auto it = r.truth_key.empty() ? truth.end() : truth.find(r.truth_key);
      const double tv = it == truth.end() ? kNaN : it->second;
      tab << cell(tv, kNaN, r.scale);
      const double best = std::isfinite(r.fit_v) ? r.fit_v : r.id_v;
      if (std::isfinite(tv) && tv != 0.0 && std::isfinite(best)) {
        char b[32];
        std::snprintf(b, sizeof b, "%+.3f %%", 100.0 * (best / tv - 1.0));
        tab << "<td>" << b << "</td>";
      } else {
        tab << "<td>&ndash;</td>";
      }
    }
    tab << "</tr>\n";
  }
  tab << "</tbody></table>\n";
  return tab.str() + facts(d, has_truth, truth_source);
}

}  // namespace flexid::app::report
