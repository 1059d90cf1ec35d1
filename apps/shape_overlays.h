// The simulated shapes for the report's Fig. 6: the experiment (beam or plate) simulated at the fitted
// E and alpha, its outline at instants over one period mapped to footage pixels through the
// calibration (its planar map or its perspective camera).
#pragma once

#include <limits>
#include <string>

#include "flexid/ancf/experiments.h"
#include "flexid/tracker/camera_model.h"
#include "report/report.h"

namespace flexid::app {

/// What the shapes are simulated with; NaN: the experiment's own value (f1: one period of 1 s).
struct FittedValues {
  double youngs_modulus_pa = std::numeric_limits<double>::quiet_NaN();
  double alpha_per_s = std::numeric_limits<double>::quiet_NaN();  ///< used with a fitted E only
  double f1_hz = std::numeric_limits<double>::quiet_NaN();        ///< the instants span 1 / f1
};

/// E and alpha from fit.json, f1 from identify.json's first mode. A path that is empty, a file that
/// cannot be read or a key that is absent leaves that value NaN.
FittedValues read_fitted_values(const std::string& fit_json, const std::string& identify_json);

/// The experiment of `experiment_yaml` simulated over one period 1/f1 and its outline (the beam's
/// centreline, 8 points per element; the plate's mid-surface boundary) at `instants` equally spaced
/// instants from 0 to 1/f1, through `calibration_yaml`'s world -> image map. Never throws: without
/// an experiment or calibration, or when a file is bad or the simulation fails, the result has no
/// instants and `problem` says why.
report::ShapeOverlays shape_overlays(const std::string& experiment_yaml, const std::string& calibration_yaml,
                                     const FittedValues& fitted, int instants = 9);
/// The same from values already read (`flexid run`).
report::ShapeOverlays shape_overlays(const ancf::AnyExperiment& experiment, const tracker::CameraCalibration& calibration,
                                     const FittedValues& fitted, int instants = 9);

}  // namespace flexid::app
