// The circular target: what it looks like (its radial profile), finding it in a frame, and its
// sub-pixel centre.
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

namespace flexid::tracker {

/// light: the target's centre is brighter than what surrounds it (the paper's light disk in a dark
/// ring); dark: a dark dot on a light background. automatic: whichever the footage shows.
enum class Polarity { automatic, light, dark };

/// Frames everywhere in the tracker: grey CV_8U, CV_16U or CV_32F, or BGR/BGRA colour (converted to
/// grey, in float, only where the tracker looks).

/// What detection learned about one target, used for every later frame.
struct TargetModel {
  Polarity polarity = Polarity::light;  ///< light or dark, never automatic
  double radius_px = 0.0;    ///< edge of the centre disk (half-way between disk and surround levels)
  double surround_px = 0.0;  ///< outer edge of the dark ring; for a plain dot, the extent of the surround used
  bool ring = false;         ///< a ring darker (light polarity) than the far background was found
  double contrast = 0.0;     ///< |disk level - surround level| in the first frame, grey levels
  std::vector<float> profile;  ///< mean grey level at radius (i + 0.5) * profile_step_px, first frame
  double profile_step_px = 0.25;
  cv::Mat1f model;           ///< the rotationally symmetric model patch, centre at its middle pixel

  /// Radius of the centroid window (inside the ring) and the annulus where the local background is
  /// fitted as a plane.
  double window_px() const;
  double background_inner_px() const;
  double background_outer_px() const;
};

struct DetectOptions {
  Polarity polarity = Polarity::automatic;
  cv::Rect roi;                        ///< empty: the whole frame
  std::vector<cv::Point2d> seeds;      ///< approximate centres; when given, one target per seed
  int count = 1;                       ///< targets wanted without seeds
  double min_radius_px = 2.0;
  double max_radius_px = 0.0;          ///< 0: a quarter of the smaller image side
};

struct Detection {
  cv::Point2d centre;  ///< sub-pixel centre in the frame
  double quality = 0;  ///< normalised correlation with its own rotationally symmetric model, [0, 1]
  double score = 0;
  TargetModel model;
};

/// Finds circular targets: candidate blobs of either polarity above the local background (a
/// difference of Gaussians thresholded at several levels), then for each its radial profile (ring or
/// not), its sub-pixel centre, and how well a rotationally symmetric model explains it. Candidates
/// that are not round (quality < 0.85) are refused. Ringed targets (the paper's) rank above plain
/// disks, then quality x contrast. Returns at most `count` (or one per seed: the candidate nearest
/// the seed), sorted by u then v (seeds: in seed order). Empty when nothing qualifies.
std::vector<Detection> detect_targets(const cv::Mat& frame, const DetectOptions& options);

/// The model of a target centred near `centre` (radial profile, ring, radii); nullopt when the
/// profile shows no disk of the requested polarity.
std::optional<TargetModel> measure_target(const cv::Mat& frame, cv::Point2d centre, Polarity polarity, double radius_guess_px);

/// Sub-pixel centre by a background-corrected intensity centroid: the local background is a plane
/// fitted over the annulus (inside the ring for a ringed target), the centroid of
/// polarity * (I - plane) is taken over a disk window (soft 1-px edge) between the disk edge and
/// the ring's outer edge, and the window re-centred until it moves less than 1e-4 px. Unbiased for
/// a symmetric target under a symmetric blur; a linear illumination gradient g (relative, per px)
/// biases it by g r^2 / 4. nullopt when the window leaves the frame or the weights vanish.
std::optional<cv::Point2d> refine_centre(const cv::Mat& frame, cv::Point2d start, const TargetModel& model);

/// Normalised cross-correlation (gain- and offset-invariant) between the frame around `centre` and
/// the model rendered at that sub-pixel centre, clamped to [0, 1]; 0 when the patch leaves the frame.
/// With a `streak` (motion blur: the target's travel during the exposure [px]) the model is the mean
/// of the sharp model over centre + s streak, s in [-1/2, 1/2] (one sample per px of streak, at most 16).
double model_correlation(const cv::Mat& frame, cv::Point2d centre, const TargetModel& model, cv::Point2d streak = {0, 0});

}  // namespace flexid::tracker
