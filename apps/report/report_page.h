// The report's HTML page: the stages, the parameter table, the notes and the figures, with the
// charting library and the script that renders the figures inlined (no file loaded from outside).
// Without the library the figures' PNG copies are inlined instead and the page says why.
#pragma once

#include <string>
#include <vector>

#include "report/figures.h"
#include "report/report_data.h"

namespace flexid::app::report {

/// The stages as a table (state ok / failed / not run, time, message).
std::string stage_table(const std::vector<StageStatus>& stages);

/// E, alpha, beta, f1, f2, zeta1, zeta2, time shift and residual RMS from identify and fit with their
/// standard errors (and the truth and fit / true - 1 when known), then the fit's termination and
/// the tracking's facts.
std::string parameter_table(const ReportData& d, const std::map<std::string, double>& truth,
                            const std::string& truth_source);

/// FIT.json's uncertainty budget of E and alpha as a table (component, kind, std, share, the
/// input's tolerance and whether it is the default); "" when the fit has none.
std::string uncertainty_table(const ReportData& d);

/// The whole page. `figures` in page order (their PNGs in `figures.dir`), `notes` what could not be drawn.
std::string report_page(const ReportInput& in, const ReportData& d, const FigureSet& figures,
                        const std::vector<std::string>& notes);

}  // namespace flexid::app::report
