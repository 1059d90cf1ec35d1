// The JSON files the report reads (apps/report/report_data.cc): the input as identify.json and as
// fit.json of one report; read_report_data never throws, whatever the files hold.
#include "fuzz_file.h"
#include "report/chart_assets.h"
#include "report/report_data.h"

namespace flexid::app::report {
// The harness needs no charting library (the page is not written).
ChartLibrary chart_library() { return {}; }
}  // namespace flexid::app::report

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace flexid::app::report;
  ReportInput in;
  in.identify_json = flexid::fuzz::write_file("identify.json", data, size);
  in.fit_json = flexid::fuzz::write_file("fit.json", data, size);
  try {
    const ReportData d = read_report_data(in);
    (void)read_warnings(d.id, "identify");
    (void)read_warnings(d.fit, "fit");
    (void)read_trust(d.id);
    (void)read_trust(d.fit);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "the report's reader threw %s\n", e.what());
    std::abort();
  }
  return 0;
}
