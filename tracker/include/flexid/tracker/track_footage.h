// The tracking loop: footage in, one TrackPoint per target per frame out (what `flexid track` and
// `flexid run` do with one camera).
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "flexid/tracker/footage.h"
#include "flexid/tracker/target.h"
#include "flexid/tracker/tracker.h"

namespace flexid::tracker {

/// target: circular targets found in the first frame (detect_targets) and followed by
/// TargetTracker; patch: a textured patch at each seed followed by PatchTracker (`--method template`).
enum class TrackingMethod { target, patch };

struct TrackingOptions {
  TrackingMethod method = TrackingMethod::target;
  /// First-frame detection: polarity, roi, seeds (one target per seed, in seed order) and count
  /// (targets wanted without seeds; with seeds it must be 1 or the number of seeds).
  DetectOptions detect;
  TrackerOptions tracker;
  int patch_px = 21;          ///< patch side for TrackingMethod::patch (made odd; at least 5)
  /// On damaged footage (FootageError after some frames), keep the frames before the damage and
  /// return them with Track::damage set, instead of throwing.
  bool partial = false;
  /// Flag frames that repeat the previous one (RepeatedFrames): Track::repeated; their positions are
  /// measured where the target was, and the motion is carried over them.
  bool flag_repeated = true;
  size_t prefetch_depth = 16; ///< frames decoded ahead on a second thread (0: none)

  /// The number of targets followed: one per seed, else detect.count.
  int target_count() const { return detect.seeds.empty() ? detect.count : static_cast<int>(detect.seeds.size()); }
  /// Throws std::invalid_argument naming the bad option: count < 1, seeds and count disagreeing,
  /// patch without seeds, a patch under 5 px, min_quality outside [0, 1), a negative search radius
  /// or ROI size.
  void validate() const;
};

/// Why a track could not start: the footage carries no frame rate (give FootageOptions::fps_override),
/// or fewer targets than asked for were found in the first frame.
class TrackingError : public std::runtime_error {
 public:
  enum class Reason { no_frame_rate, targets_not_found };
  TrackingError(Reason reason, const std::string& what, int found = 0, int wanted = 0)
      : std::runtime_error(what), reason_(reason), found_(found), wanted_(wanted) {}
  Reason reason() const { return reason_; }
  /// targets_not_found: how many qualified, and how many were asked for.
  int found() const { return found_; }
  int wanted() const { return wanted_; }

 private:
  Reason reason_;
  int found_, wanted_;
};

/// One target over the whole track.
struct TargetSummary {
  long found = 0;               ///< frames where it was found
  double lowest_quality = 1.0;  ///< over the frames where it was found (1 when never found)
  long below_0_9 = 0;           ///< found frames with quality < 0.9
  std::vector<std::pair<long, long>> lost_runs;  ///< runs of lost frames [first, last]
};

struct Track {
  FootageInfo info;   ///< the footage as read (fps after the override, its notes)
  double fps = 0.0;   ///< frames per second of the track: t_s = frame / fps
  /// rows[frame][target]: every frame read, in order; targets in detection order (sorted by u then
  /// v; with seeds, seed order).
  std::vector<std::vector<TrackPoint>> rows;
  /// repeated[frame]: the frame repeats the previous one (RepeatedFrames); as long as rows.
  std::vector<bool> repeated;
  /// The frames that are there but cannot be read (FootageReader::read's empty frames: a number
  /// missing from an image folder's numbering, an image or a video frame that does not decode); they
  /// are lost for every target and the track goes on.
  std::vector<long> unreadable;
  /// Empty when the footage was read to its end; else (TrackingOptions::partial) what damaged it,
  /// and rows holds the frames before the damage.
  std::string damage;

  int target_count() const { return rows.empty() ? 0 : static_cast<int>(rows.front().size()); }
  TargetSummary summary(int target) const;
  long repeated_frames() const;  ///< frames flagged repeated
  /// Lines without a trailing newline, each starting with `prefix`: "N frames at F fps (source),
  /// format"; "note: ..." per footage note; "n frame(s) cannot be read (lost): a, b, ..." and "n frame(s) repeat the previous one ...: a, b, ..." (the
  /// first 8) when some do; per target "target k: found in n of N frames[, lowest
  /// quality q, m frames below 0.9][; lost in frames a-b, c[, ... (r runs)]]" (the first 8 runs).
  /// The damage is not in it (see `damage`).
  std::string brief_report(const std::string& prefix = "") const;
};

/// Opens `path` (open_footage), reads it (decoding ahead on a second thread), finds the targets in
/// the first frame (or takes the patches at the seeds) and follows them through every frame.
/// `progress(frames done, frames announced or -1)` is called after every frame when given.
/// Throws std::invalid_argument (bad options; an image folder without a frame rate; a patch the
/// PatchTracker refuses), FootageError (footage that cannot be opened; damage, unless
/// options.partial and at least one frame was read: frames_read() = the frames tracked before it;
/// "holds no frames"), TrackingError (no frame rate; targets not found).
Track track_footage(const std::string& path, const FootageOptions& footage, const TrackingOptions& options,
                    const std::function<void(long frame, long total)>& progress = {});

}  // namespace flexid::tracker
