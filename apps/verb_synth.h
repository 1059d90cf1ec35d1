// flexid synth: synthetic high-speed footage of a simulated experiment, and its exact truth.
#pragma once

#include <string>


namespace flexid::app {

struct SynthArgs {
  std::string experiment;   ///< experiment.yaml
  std::string calibration;  ///< calibration.yaml: planar keys, one perspective camera, or two (with output2)
  std::string output;       ///< VIDEO: .avi / .mkv / .mp4 / folder ending in '/' (camera 1's)
  std::string output2;      ///< camera 2's VIDEO (a stereo calibration); empty: one camera
  std::string truth;        ///< TRUTH.csv (frame,t_s,u_px,v_px,x_m,y_m[,z_m][,u2_px,v2_px]); empty: none
  // Camera.
  double fps = 200.0;
  int width = 640, height = 480;
  bool size_given = false;   ///< --width/--height given (else a perspective camera's image_size_px wins)
  double exposure_s = -1.0;  ///< < 0: half the frame interval (a 180-degree shutter)
  int subframes = 5;         ///< instants averaged over the exposure (motion blur)
  int supersample = 4;
  double duration_s = -1.0;  ///< < 0: the experiment's simulation.duration_s
  // Picture.
  double background = 0.6;
  double read_noise = 0.01, shot_noise = 0.0;
  double flicker = 0.0, flicker_hz = 100.0;
  double k1 = 0.0, k2 = 0.0;
  int bit_depth = 8;
  unsigned long long seed = 1;
  // Scene.
  double target_diameter_m = 0.020;  ///< outer diameter of the target (light disk in a dark ring)
  double target_ring = 0.3;          ///< ring width as a fraction of the outer radius
  double tip_length_m = 0.020;       ///< the tip body drawn as a rectangle: along the tip tangent
  double tip_height_m = 0.012;       ///<   and along its normal, centred on its centre of mass
  double tip_depth_m = 0.012;        ///<   and along w (a plate's tip body is drawn as a box)
  bool quiet = false;
};

void run_synth(const SynthArgs& args);

}  // namespace flexid::app
