// The report's figures. Each function adds its interactive figure (a Vega-Lite spec) and the
// gnuplot commands of its PNG copy to a FigureSet, or a note saying why it could not be drawn.
// Beam and plate share the signal figures (spectrum, decay); the path figures come in a beam
// (x, y) and a plate (x, y, z) form, chosen by ReportData::plate.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "report/gnuplot.h"
#include "report/report_data.h"

namespace flexid::app::report {

struct Figure {
  std::string id;       ///< the page element's id, e.g. "fig-spectrum"
  std::string title;    ///< its heading
  std::string caption;  ///< what it shows
  std::string png;      ///< its PNG copy's file name in figures/
  nlohmann::json spec;  ///< the Vega-Lite specification
  std::vector<Warning> warnings = {};  ///< shown in its caption (identify's or the fit's, about what it shows)
};

/// What the figure functions add to.
struct FigureSet {
  explicit FigureSet(const std::filesystem::path& figures_dir) : dir(figures_dir), gnuplot(figures_dir) {}
  std::filesystem::path dir;  ///< figures/
  std::vector<Figure> figures;
  Gnuplot gnuplot;                 ///< the PNG copies of the interactive figures
  std::vector<std::string> pngs;   ///< PNGs written directly (OpenCV), paths
  std::vector<std::string> notes;  ///< what could not be drawn, and why
};

/// Paper Fig. 8 (beam): measured and fitted x, y over time, the residual below.
void add_path_time_figure(const ReportData& d, FigureSet* out);
/// Paper Figs. 3, 13: the amplitude spectrum of identify's signal with the identified modes.
void add_spectrum_figure(const ReportData& d, FigureSet* out);
/// Paper Fig. 12: the detrended signal, its peaks and the first mode's decay envelope.
void add_decay_figure(const ReportData& d, FigureSet* out);
/// The first mode's damping ratio against amplitude (identify's sliding windows, else its amplitude
/// bands), with +- one standard error.
void add_damping_amplitude_figure(const ReportData& d, FigureSet* out);
/// Paper Fig. 10 (beam): the tip path in the plane, measured and fitted.
void add_path_plane_figure(const ReportData& d, FigureSet* out);
/// The plate: measured and fitted x, y, z over time, the residuals below.
void add_plate_time_figure(const ReportData& d, FigureSet* out);
/// The plate: the tip path in space as three projections (x-y side, x-z top, z-y end view).
void add_plate_space_figure(const ReportData& d, FigureSet* out);
/// Measured and fitted marker in pixels (u, v over time), when the trace has pixel columns.
void add_pixel_figure(const ReportData& d, FigureSet* out);
/// Two cameras: the triangulation's reprojection error over time (the track's reprojection_px).
void add_reprojection_figure(const ReportData& d, FigureSet* out);
/// Paper Fig. 6: the shapes over the footage's first frame, with the tracked marker at those instants.
void add_shapes_figure(const ReportData& d, const ShapeOverlays& shapes, const std::string& video, FigureSet* out);

}  // namespace flexid::app::report
