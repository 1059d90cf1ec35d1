// write_report: read the stage files, draw the figures (the beam's or the plate's path figures,
// then the shared ones), run gnuplot for the PNG copies, write the page.
#include "report/report.h"

#include <filesystem>

#include "atomic_file.h"
#include "input_error.h"
#include "report/figures.h"
#include "report/report_data.h"
#include "report/report_page.h"

namespace flexid::app::report {

namespace fs = std::filesystem;

ReportOutput write_report(const ReportInput& in) {
  ReportOutput out;
  const fs::path dir(in.out_dir);
  std::error_code ec;
  fs::create_directories(dir / "figures", ec);
  if (ec) throw InputError(in.out_dir, "cannot create the report folder: " + ec.message());
  out.html = (dir / "report.html").string();

  const ReportData d = read_report_data(in);
  FigureSet figs(dir / "figures");
  if (d.plate) {
    add_plate_time_figure(d, &figs);
    add_spectrum_figure(d, &figs);
    add_decay_figure(d, &figs);
    add_damping_amplitude_figure(d, &figs);
    add_plate_space_figure(d, &figs);
  } else {
    add_path_time_figure(d, &figs);
    add_spectrum_figure(d, &figs);
    add_decay_figure(d, &figs);
    add_damping_amplitude_figure(d, &figs);
    add_path_plane_figure(d, &figs);
  }
  add_pixel_figure(d, &figs);
  add_reprojection_figure(d, &figs);
  add_shapes_figure(d, in.shapes, in.video, &figs);
  out.figures = static_cast<int>(figs.figures.size());

  out.notes = d.notes;
  out.notes.insert(out.notes.end(), figs.notes.begin(), figs.notes.end());
  out.pngs = figs.pngs;
  std::vector<std::string> gnuplot_pngs;
  figs.gnuplot.run(&gnuplot_pngs, &out.notes);
  out.pngs.insert(out.pngs.begin(), gnuplot_pngs.begin(), gnuplot_pngs.end());

  write_file_atomically(out.html, report_page(in, d, figs, out.notes));
  return out;
}

}  // namespace flexid::app::report
