// Synthetic camera frames: polygons, thick polylines and ring targets drawn on an unevenly lit
// background, supersampled, motion-blurred over the exposure, distorted by a lens, with sensor noise.
// The renderer knows nothing of beams: a caller turns its geometry into these primitives (in
// undistorted pixel coordinates, u right, v down, pixel centres at integers).
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace flexid::tracker {

/// Intensities are linear, 0 (black) to 1 (full scale).
struct RenderPolygon {
  std::vector<cv::Point2d> points_px;  ///< closed, any simple polygon
  double intensity = 0.2;
};

/// A polyline of constant width with round joints and caps: every point within width/2 of it.
struct RenderPolyline {
  std::vector<cv::Point2d> points_px;
  double width_px = 1.0;
  double intensity = 0.1;
};

/// A circular target: a light disk of radius inner_radius_px inside a dark ring out to outer_radius_px
/// (no ring when outer_radius_px <= inner_radius_px).
struct RenderTarget {
  cv::Point2d centre_px;
  double inner_radius_px = 6.0;
  double outer_radius_px = 9.0;
  double disk_intensity = 0.95;
  double ring_intensity = 0.05;
};

/// One instant: drawn in this order (later over earlier): polygons, polylines, targets, overlays
/// (polygons over everything: a target seen obliquely, whose image is not a circle).
struct RenderScene {
  std::vector<RenderPolygon> polygons;
  std::vector<RenderPolyline> polylines;
  std::vector<RenderTarget> targets;
  std::vector<RenderPolygon> overlays;
};

struct RenderOptions {
  cv::Size size{640, 480};
  /// Samples per pixel along each axis; every sample is anti-aliased over its own footprint by the
  /// primitives' signed distance, so 4 gives centroids good to a few thousandths of a pixel.
  int supersample = 4;
  /// Background B(u, v) = level * (1 + gradient * (u/W - 1/2) - gradient_v * (v/H - 1/2))
  ///                              * (1 - vignette * rho^2), rho = distance from the centre / half-diagonal.
  double background_level = 0.6;
  double background_gradient = 0.25;
  double background_gradient_v = 0.1;
  double vignette = 0.25;
  /// Sensor noise per pixel, in full-scale units: sigma^2 = read_noise^2 + shot_noise^2 * I.
  double read_noise = 0.01;
  double shot_noise = 0.0;
  /// Illumination flicker: the frame's gain 1 + amplitude * sin(2 pi hz t).
  double flicker_amplitude = 0.0;
  double flicker_hz = 100.0;
  /// Radial lens distortion, OpenCV's model: camera matrix f = focal_px (0: the image width),
  /// principal point the image centre; a point at undistorted normalised radius r is imaged at
  /// radius r (1 + k1 r^2 + k2 r^4).
  double k1 = 0.0;
  double k2 = 0.0;
  double focal_px = 0.0;
  int bit_depth = 8;    ///< 8 (CV_8U) or 16 (CV_16U)
  uint64_t seed = 1;    ///< the noise of frame k depends on (seed, k) only

  /// Throws std::invalid_argument naming the first bad option.
  void validate() const;
};

/// Renders frames. Deterministic: the same options, scenes and frame index give the same bytes.
class FrameRenderer {
 public:
  explicit FrameRenderer(const RenderOptions& options);

  const RenderOptions& options() const { return options_; }

  /// The frame whose exposure is sampled by `exposure` (equally weighted instants: motion blur), at
  /// time t_s (for the flicker) with index frame_index (for the noise). CV_8U or CV_16U, one channel.
  cv::Mat render(const std::vector<RenderScene>& exposure, long frame_index, double t_s) const;

  /// The same frame before flicker, noise and quantisation: CV_64F intensities.
  cv::Mat render_exact(const std::vector<RenderScene>& exposure) const;

  /// Where the lens images an undistorted pixel position (identity without distortion).
  cv::Point2d distort(const cv::Point2d& undistorted_px) const;
  /// The inverse of distort().
  cv::Point2d undistort(const cv::Point2d& distorted_px) const;
  /// The camera matrix of the distortion model (for a calibration file).
  cv::Matx33d camera_matrix() const;

 private:
  struct Box {
    int x0, y0, x1, y1;  // supersample indices, inclusive-exclusive
  };
  Box clip_box(const std::vector<cv::Point2d>& points_px, double margin_px) const;
  void draw_scene(const RenderScene& scene, std::vector<Box>* touched) const;
  // Sample (i, j) of the supersampled grid in undistorted pixel coordinates.
  cv::Point2d sample_position(int i, int j) const;

  RenderOptions options_;
  int S_ = 4, W_ = 0, H_ = 0;          // supersample factor, supersampled size
  cv::Mat background_ss_;              // CV_32F, W_ x H_
  cv::Mat background_;                 // CV_64F, the pixel-resolution box average of background_ss_
  cv::Mat map_u_, map_v_;              // CV_32F undistorted position of each sample (empty: identity)
  mutable cv::Mat diff_, cover_, acc_;  // scratch: this instant's difference to background, coverage, sum
};

}  // namespace flexid::tracker
