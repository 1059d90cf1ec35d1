// The report's tables: the stages, the parameters from identify and fit with every warning beside
// the number it concerns, and the run's facts.
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "report/html_text.h"
#include "report/report_page.h"
#include "report/report_warnings.h"

namespace flexid::app::report {

using json = nlohmann::json;

std::string stage_table(const std::vector<StageStatus>& stages) {
  std::ostringstream st;
  st << "<table class=\"stages\"><thead><tr><th>stage</th><th>state</th><th>time</th><th>message</th></tr></thead><tbody>\n";
  for (const StageStatus& s : stages) {
    const std::string cls = s.state == "ok" ? "ok" : s.state == "failed" ? "failed" : s.state == "untrusted" ? "untrusted" : "notrun";
    std::string message = s.message;
    if (s.state == "failed" && message.empty()) message = "(no reason given)";
    st << "<tr class=\"" << cls << "\" data-stage=\"" << html_escape(s.name) << "\"><td>" << html_escape(s.name)
       << "</td><td class=\"state\">" << html_escape(cls == "notrun" ? "not run" : s.state) << "</td><td>"
       << (s.seconds > 0 ? fmt(s.seconds, 3) + " s" : "") << "</td><td>" << html_escape(message) << "</td></tr>\n";
  }
  st << "</tbody></table>\n";
  return st.str();
}

namespace {

struct Row {
  std::string name, unit;
  double scale, id_v, id_s, fit_v, fit_s;
  std::string truth_key;
  std::vector<Warning> notes;  ///< beside the row
  bool fit_untrusted = false;  ///< the fit's value is one of those an untrusted fit gives
};

// Which of a mode's rows a warning concerning the mode goes beside: damping words to zeta, the rest to f.
bool about_damping(const Warning& w) {
  for (const char* word : {"damping", "zeta", "decrement", "decay"})
    if (w.code.find(word) != std::string::npos) return true;
  return false;
}

// The Rayleigh rows' note when identify took them from a harmonic (rayleigh.f_hz lists the modes used).
std::vector<Warning> rayleigh_from_harmonic(const ReportData& d) {
  std::vector<Warning> out;
  const json& id = d.id;
  if (!(id.is_object() && id.contains("rayleigh") && id["rayleigh"].is_object())) return out;
  const json& fs = id["rayleigh"].contains("f_hz") ? id["rayleigh"]["f_hz"] : json();
  if (!fs.is_array()) return out;
  for (const json& f : fs)
    for (const Mode& m : d.modes)
      if (f.is_number() && m.harmonic() && std::abs(f.get<double>() - m.f) <= 1e-3 * std::abs(m.f))
        out.push_back({"identify", "rayleigh_from_harmonic", "untrusted",
                       "from the " + mode_label(m, false) + " peak at " + fmt(m.f, 5) +
                           " Hz: a harmonic is not a mode, so this Rayleigh constant is not a material property",
                       "rayleigh"});
  return out;
}

void add(std::vector<Warning>* to, const std::vector<Warning>& more) { to->insert(to->end(), more.begin(), more.end()); }

std::vector<Row> material_rows(const ReportData& d) {
  const json& id = d.id;
  const json& fit = d.fit;
  const json ray = id.is_object() && id.contains("rayleigh") ? id["rayleigh"] : json::object();
  auto num = json_number;
  std::vector<Row> rows = {
      {"E (Young's modulus)", "GPa", 1e-9, num(id, "youngs_modulus_pa"), num(id, "youngs_modulus_std_pa"),
       num(fit, "youngs_modulus_pa"), num(fit, "youngs_modulus_std_pa"), "youngs_modulus_pa", {}, true},
      {"&alpha; (Rayleigh, mass)", "1/s", 1.0, num(ray, "alpha_per_s"), num(ray, "alpha_std_per_s"),
       num(fit, "alpha_per_s"), num(fit, "alpha_std_per_s"), "alpha_per_s", {}, true},
      {"&beta; (Rayleigh, stiffness)", "s", 1.0, num(ray, "beta_s"), num(ray, "beta_std_s"), num(fit, "beta_s"),
       num(fit, "beta_std_s"), "beta_s", {}, false},
  };
  add(&rows[0].notes, warnings_concerning(d, "youngs_modulus_pa"));
  for (size_t r : {1, 2}) {
    add(&rows[r].notes, warnings_concerning(d, "rayleigh"));
    add(&rows[r].notes, rayleigh_from_harmonic(d));
  }
  add(&rows[1].notes, warnings_concerning(d, "alpha_per_s"));
  add(&rows[2].notes, warnings_concerning(d, "beta_s"));
  return rows;
}

std::vector<Row> mode_rows(const ReportData& d) {
  std::vector<Row> f_rows, z_rows;
  for (size_t k = 0; k < d.modes.size(); ++k) {
    const Mode& m = d.modes[k];
    const std::string n = std::to_string(m.number);
    Row f{mode_label(m, true), "Hz", 1.0, m.f, m.f_std, kNaN, kNaN, m.harmonic() ? "" : "f" + n + "_hz", {}, false};
    Row z{m.harmonic() ? "&zeta; of " + mode_label(m, true) : "&zeta;<sub>" + n + "</sub>", "", 1.0, m.zeta, m.zeta_std,
          kNaN, kNaN, m.harmonic() ? "" : "zeta" + n, {}, false};
    if (m.possible_harmonic && !m.harmonic() && std::isfinite(d.f1) && d.f1 > 0)
      f.notes.push_back({"identify", "possible_harmonic", "warning",
                         "possibly a harmonic: " + fmt(m.f / d.f1, 4) + " x f1 (identify's possible_harmonic)",
                         mode_key(k)});
    for (const Warning& w : warnings_concerning(d, mode_key(k))) (about_damping(w) ? z : f).notes.push_back(w);
    f_rows.push_back(f);
    z_rows.push_back(z);
  }
  f_rows.insert(f_rows.end(), z_rows.begin(), z_rows.end());
  return f_rows;
}

std::vector<Row> parameter_rows(const ReportData& d) {
  std::vector<Row> rows = material_rows(d);
  const std::vector<Row> modes = mode_rows(d);
  rows.insert(rows.end(), modes.begin(), modes.end());
  Row shift{"time shift", "ms", 1e3, kNaN, kNaN, json_number(d.fit, "time_shift_s"), json_number(d.fit, "time_shift_std_s"),
            "", warnings_concerning(d, "time_shift_s"), false};
  rows.push_back(shift);
  rows.push_back({"residual RMS", "mm", 1e3, kNaN, kNaN, json_number(d.fit, "rms_residual_m"), kNaN, "", {}, false});
  return rows;
}

std::string cell(double v, double s, double scale, const std::string& cls = "") {
  const std::string td = cls.empty() ? "<td>" : "<td class=\"" + cls + "\">";
  if (!std::isfinite(v)) return td + "&ndash;</td>";
  std::string c = td + fmt(v * scale, 6);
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

// The keys a row of the table stands for; a warning concerning another key goes above the table.
bool placed_in_rows(const ReportData& d, const Warning& w) {
  static const std::set<std::string> keys = {"youngs_modulus_pa", "alpha_per_s", "beta_s", "rayleigh", "time_shift_s"};
  if (keys.count(w.concerns)) return true;
  for (size_t k = 0; k < d.modes.size(); ++k)
    if (w.concerns == mode_key(k)) return true;
  return false;
}

// Above the table: an untrusted result's reason, and the warnings about a whole result.
std::string result_notes(const ReportData& d) {
  std::vector<Warning> whole;
  if (!d.id_trust.trusted) whole.push_back({"identify", "untrusted", "untrusted", d.id_trust.reason, ""});
  if (!d.fit_trust.trusted) whole.push_back({"fit", "untrusted", "untrusted", d.fit_trust.reason, ""});
  for (const Warning& w : d.warnings)
    if (!placed_in_rows(d, w)) whole.push_back(w);
  if (whole.empty()) return "";
  return "<div class=\"result-notes\">" + warning_notes(whole) + "</div>\n";
}

std::string truth_cells(const Row& r, const std::map<std::string, double>& truth) {
  const auto it = r.truth_key.empty() ? truth.end() : truth.find(r.truth_key);
  const double tv = it == truth.end() ? kNaN : it->second;
  std::string c = cell(tv, kNaN, r.scale);
  const double best = std::isfinite(r.fit_v) ? r.fit_v : r.id_v;
  if (std::isfinite(tv) && tv != 0.0 && std::isfinite(best)) {
    char b[32];
    std::snprintf(b, sizeof b, "%+.3f %%", 100.0 * (best / tv - 1.0));
    return c + "<td>" + b + "</td>";
  }
  return c + "<td>&ndash;</td>";
}

}  // namespace

std::string parameter_table(const ReportData& d, const std::map<std::string, double>& truth,
                            const std::string& truth_source) {
  const bool has_truth = !truth.empty();
  std::ostringstream tab;
  tab << result_notes(d);
  tab << "<table class=\"params\"><thead><tr><th>quantity</th><th>unit</th><th>identify</th><th>fit</th>"
      << (has_truth ? "<th>true</th><th>fit / true &minus; 1</th>" : "") << "<th>notes</th></tr></thead><tbody>\n";
  for (Row& r : parameter_rows(d)) {
    const bool untrusted = r.fit_untrusted && !d.fit_trust.trusted;
    if (untrusted) r.notes.insert(r.notes.begin(), {"fit", "untrusted", "untrusted", d.fit_trust.reason, ""});
    tab << "<tr" << (r.notes.empty() ? "" : " class=\"noted\"") << "><td>" << r.name << "</td><td>" << r.unit << "</td>"
        << cell(r.id_v, r.id_s, r.scale) << cell(r.fit_v, r.fit_s, r.scale, untrusted ? "untrusted" : "");
    if (has_truth) tab << truth_cells(r, truth);
    tab << "<td class=\"notes\">" << warning_notes(r.notes) << "</td></tr>\n";
  }
  tab << "</tbody></table>\n";
  return tab.str() + facts(d, has_truth, truth_source);
}

}  // namespace flexid::app::report
