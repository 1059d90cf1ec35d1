// The report's uncertainty budget: FIT.json's `uncertainty` as a table of components with their
// standard uncertainty and share of the total variance, for E and alpha.
#include <cmath>
#include <sstream>

#include "report/html_text.h"
#include "report/report_page.h"

namespace flexid::app::report {

using json = nlohmann::json;

namespace {

const json* budget_of(const json& fit, const char* key) {
  if (!fit.is_object() || !fit.contains("uncertainty") || !fit["uncertainty"].is_object()) return nullptr;
  const json& u = fit["uncertainty"];
  return u.contains(key) && u[key].is_object() && u[key].contains("components") ? &u[key] : nullptr;
}

// The std and share of component `name` in a parameter's budget (NaN when absent).
std::pair<double, double> entry(const json* b, const std::string& name) {
  if (!b) return {kNaN, kNaN};
  for (const json& c : (*b)["components"])
    if (c.value("name", "") == name) return {json_number(c, "std"), json_number(c, "share")};
  return {kNaN, kNaN};
}

std::string cells(std::pair<double, double> v, double scale) {
  if (!std::isfinite(v.first)) return "<td>&ndash;</td><td>&ndash;</td>";
  return "<td>" + fmt(v.first * scale, 2) + "</td><td>" + fmt(100.0 * v.second, 2) + " %</td>";
}

std::string input_text(const json& c) {
  if (c.value("kind", "") != "B") return html_escape(c.value("description", ""));
  std::string t = fmt(json_number(c, "input_std"), 3) + " " + html_escape(c.value("input_unit", ""));
  if (c.value("default", false)) t += " (default: " + html_escape(c.value("default_rule", "")) + ")";
  return t;
}

}  // namespace

std::string uncertainty_table(const ReportData& d) {
  const json* e = budget_of(d.fit, "youngs_modulus_pa");
  const json* a = budget_of(d.fit, "alpha_per_s");
  if (!e) return "";
  std::ostringstream t;
  t << "<h3>Uncertainty budget of the fit</h3>\n<table class=\"budget\"><thead><tr><th>component</th><th>kind</th>"
       "<th>E [GPa]</th><th>share</th><th>&alpha; [1/s]</th><th>share</th><th>tolerance / what</th></tr></thead>"
       "<tbody>\n";
  for (const json& c : (*e)["components"]) {
    const std::string name = c.value("name", "");
    t << "<tr data-component=\"" << html_escape(name) << "\"><td>" << html_escape(name) << "</td><td>"
      << html_escape(c.value("kind", "")) << "</td>" << cells(entry(e, name), 1e-9) << cells(entry(a, name), 1.0)
      << "<td>" << input_text(c) << "</td></tr>\n";
  }
  t << "<tr class=\"total\"><td>total (root-sum-square)</td><td></td><td>" << fmt(json_number(*e, "total") * 1e-9, 2)
    << "</td><td>100 %</td><td>" << (a ? fmt(json_number(*a, "total"), 2) : "&ndash;") << "</td><td>100 %</td><td>"
    << "white-noise standard error alone: E " << fmt(json_number(*e, "white_noise_std") * 1e-9, 2) << " GPa"
    << (a ? ", &alpha; " + fmt(json_number(*a, "white_noise_std"), 2) + " 1/s" : "") << "</td></tr>\n</tbody></table>\n";
  const json& m = d.fit.contains("uncertainty_method") ? d.fit["uncertainty_method"] : json();
  if (m.is_object() && m.contains("not_included") && m["not_included"].is_array() && !m["not_included"].empty()) {
    t << "<p class=\"caption\">Not in the budget:";
    for (const json& n : m["not_included"]) t << " " << html_escape(n.is_string() ? n.get<std::string>() : "") << ";";
    t << "</p>\n";
  }
  return t.str();
}

}  // namespace flexid::app::report
