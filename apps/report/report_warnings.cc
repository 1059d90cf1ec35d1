#include "report/report_warnings.h"

#include "report/html_text.h"

namespace flexid::app::report {

using json = nlohmann::json;

namespace {
std::string string_or(const json& j, const char* key, const std::string& otherwise) {
  return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : otherwise;
}
}  // namespace

std::vector<Warning> read_warnings(const json& result, const std::string& stage) {
  std::vector<Warning> out;
  if (!result.is_object()) return out;
  if (!result.contains("warnings") && result.contains("warning") && result["warning"].is_string())
    out.push_back({stage, "", "warning", result["warning"].get<std::string>(), ""});  // fit.json's one warning
  if (!(result.contains("warnings") && result["warnings"].is_array())) return out;
  for (const json& w : result["warnings"]) {
    if (w.is_string()) {
      out.push_back({stage, "", "warning", w.get<std::string>(), ""});
    } else if (w.is_object()) {
      Warning x{stage, string_or(w, "code", ""), string_or(w, "severity", "warning"), string_or(w, "text", ""),
                string_or(w, "concerns", "")};
      if (x.severity != "untrusted") x.severity = "warning";
      if (x.text.empty()) x.text = x.code.empty() ? "(a warning without text)" : x.code;
      out.push_back(x);
    }
  }
  return out;
}

Trust read_trust(const json& result) {
  Trust t;
  if (!(result.is_object() && result.contains("trusted") && result["trusted"] == false)) return t;
  t.trusted = false;
  t.reason = string_or(result, "untrusted_reason", "");
  if (t.reason.empty()) t.reason = "the result says it cannot be trusted (no reason given)";
  return t;
}

std::vector<Warning> warnings_concerning(const ReportData& d, const std::string& concerns, const std::string& stage) {
  std::vector<Warning> out;
  for (const Warning& w : d.warnings)
    if (w.concerns == concerns && (stage.empty() || w.stage == stage)) out.push_back(w);
  return out;
}

std::vector<Warning> warnings_with_code(const ReportData& d, const std::string& code) {
  std::vector<Warning> out;
  for (const Warning& w : d.warnings) {
    bool about_harmonic = false;
    if (code == "harmonic")
      for (size_t k = 0; k < d.modes.size(); ++k) about_harmonic = about_harmonic || (d.modes[k].harmonic() && w.concerns == mode_key(k));
    if (w.code == code || about_harmonic) out.push_back(w);
  }
  return out;
}

std::string warning_note(const Warning& w) {
  return "<span class=\"wnote " + w.severity + "\" data-concerns=\"" + html_escape(w.concerns) + "\"" +
         (w.code.empty() ? "" : " data-code=\"" + html_escape(w.code) + "\"") + ">" +
         (w.severity == "untrusted" ? "untrusted, " : "") + html_escape(w.stage) + ": " + html_escape(w.text) +
         "</span>";
}

std::string warning_notes(const std::vector<Warning>& warnings) {
  std::string s;
  for (const Warning& w : warnings) s += warning_note(w);
  return s;
}

std::string mode_key(size_t k) { return "modes[" + std::to_string(k) + "]"; }

std::string mode_label(const Mode& m, bool html) {
  if (m.harmonic())
    return std::to_string(m.harmonic_order) + (html ? " &times; f<sub>1</sub> (harmonic)" : " x f1 (harmonic)");
  return html ? "f<sub>" + std::to_string(m.number) + "</sub>" : "f" + std::to_string(m.number);
}

}  // namespace flexid::app::report
