// Identify's and the fit's warnings on the page: as a coloured note beside the number they concern
// (the parameter table), above the table (the whole result), or in a figure's caption.
#pragma once

#include <string>
#include <vector>

#include "report/report_data.h"

namespace flexid::app::report {

/// The warnings concerning `concerns` ("youngs_modulus_pa", "modes[1]", "" for the whole result, ...)
/// of `stage` ("identify", "fit"; empty: either).
std::vector<Warning> warnings_concerning(const ReportData& d, const std::string& concerns,
                                         const std::string& stage = "");

/// The warnings a figure shows in its caption: those with `code`, and (for the spectrum) those
/// concerning a harmonic.
std::vector<Warning> warnings_with_code(const ReportData& d, const std::string& code);

/// One note: `<span class="wnote SEVERITY" data-concerns=..>STAGE: TEXT</span>`, "untrusted" in a
/// stronger colour than "warning".
std::string warning_note(const Warning& w);

/// The notes of `warnings`, one after the other (empty when there is none).
std::string warning_notes(const std::vector<Warning>& warnings);

/// `modes[K]` for the mode with index K.
std::string mode_key(size_t k);

/// The mode's label: "f<sub>2</sub>" (html) or "f2"; a harmonic "2 &times; f<sub>1</sub>
/// (harmonic)" or "2 x f1 (harmonic)".
std::string mode_label(const Mode& m, bool html);

}  // namespace flexid::app::report
