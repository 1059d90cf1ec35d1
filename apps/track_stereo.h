// flexid track LEFT RIGHT --calibration STEREO.yaml: the target tracked in both views and
// triangulated (TRACK.csv's z_m, u2_px, v2_px, reprojection_px; interface.md).
#pragma once

#include "flexid/tracker/track_footage.h"
#include "verb_track.h"

namespace flexid::app {

/// The command line's tracking options as the library's (InputError naming the option).
tracker::TrackingOptions tracking_options(const TrackArgs& args);
/// tracker::track_footage on args.video, its errors as InputError naming that file.
tracker::Track track_or_explain(const TrackArgs& args, const tracker::TrackingOptions& options);

/// Both footages tracked (in parallel), checked against each other and the calibration (two
/// cameras, equal frame counts unless --partial, equal frame rates, image sizes as calibrated), and
/// triangulated frame by frame. Throws InputError naming the file.
TrackResult stereo_track_to_csv(const TrackArgs& args);

}  // namespace flexid::app
