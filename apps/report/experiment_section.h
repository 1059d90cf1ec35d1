// The report's account of the experiment: the structure and how it was simulated (experiment.yaml),
// the footage and the frame rate used, the calibration, flexid's version, the command that wrote
// the report and the one that reproduces the run.
#pragma once

#include <string>

#include "report/report_data.h"

namespace flexid::app::report {

/// The section's HTML: one table per part (structure, footage, calibration, provenance); a file that
/// cannot be read is said so in its part. Never throws.
std::string experiment_section(const ReportInput& in, const ReportData& d);

}  // namespace flexid::app::report
