#include "flexid/tracker/track_footage.h"

#include "flexid/tracker/repeated_frames.h"

#include <algorithm>
#include <memory>
#include <optional>
#include <sstream>

namespace flexid::tracker {

namespace {

// A TargetTracker or a PatchTracker.
class AnyTracker {
 public:
  explicit AnyTracker(TargetTracker t) : target_(std::move(t)) {}
  explicit AnyTracker(PatchTracker p) : patch_(std::move(p)) {}
  TrackPoint track(const cv::Mat& f, bool repeated) { return target_ ? target_->track(f, repeated) : patch_->track(f, repeated); }

 private:
  std::optional<TargetTracker> target_;
  std::optional<PatchTracker> patch_;
};

// The trackers of the first frame: patches at the seeds, or the targets detection finds.
std::vector<AnyTracker> start_trackers(const cv::Mat& first, const TrackingOptions& o) {
  std::vector<AnyTracker> trackers;
  const int n = o.target_count();
  if (o.method == TrackingMethod::patch) {
    for (const cv::Point2d& s : o.detect.seeds) trackers.emplace_back(PatchTracker(first, s, o.patch_px, o.tracker));
    return trackers;
  }
  DetectOptions det = o.detect;
  det.count = n;
  const std::vector<Detection> found = detect_targets(first, det);
  if (found.size() < static_cast<size_t>(n)) {
    const int k = static_cast<int>(found.size());
    throw TrackingError(TrackingError::Reason::targets_not_found,
                        det.seeds.empty() ? "found " + std::to_string(k) + " of " + std::to_string(n) + " circular targets in the first frame"
                                          : "no circular target near a seed point in the first frame",
                        k, n);
  }
  for (const Detection& d : found) trackers.emplace_back(TargetTracker(d, o.tracker));
  return trackers;
}

}  // namespace

void TrackingOptions::validate() const {
  if (detect.count < 1) throw std::invalid_argument("the number of targets must be at least 1");
  if (!detect.seeds.empty() && detect.count != 1 && static_cast<int>(detect.seeds.size()) != detect.count)
    throw std::invalid_argument("give one seed per target (" + std::to_string(detect.count) + ")");
  if (method == TrackingMethod::patch && detect.seeds.empty()) throw std::invalid_argument("the patch method needs a seed per patch");
  if (method == TrackingMethod::patch && (patch_px | 1) < 5) throw std::invalid_argument("the template patch must be at least 5 px");
  if (!(tracker.min_quality >= 0 && tracker.min_quality < 1)) throw std::invalid_argument("the minimum quality must be in [0, 1)");
  if (!(tracker.max_search_px >= 0)) throw std::invalid_argument("the search radius must not be negative");
  if (detect.roi.width < 0 || detect.roi.height < 0) throw std::invalid_argument("the detection ROI must not have a negative size");
}

Track track_footage(const std::string& path, const FootageOptions& footage, const TrackingOptions& options,
                    const std::function<void(long, long)>& progress) {
  options.validate();
  std::unique_ptr<FootageReader> reader = open_footage(path, footage);
  Track t;
  t.info = reader->info();
  if (!(t.info.fps > 0)) throw TrackingError(TrackingError::Reason::no_frame_rate, "the footage carries no frame rate");
  t.fps = t.info.fps;
  // RepeatedFrames keeps the previous frame: prefetched frames are copies of their own.
  const bool own_buffers = options.prefetch_depth > 0 || reader->fresh_frames();
  if (options.prefetch_depth > 0) reader = prefetch(std::move(reader), options.prefetch_depth);
  // The count a header announces, up to a million rows: a damaged header must not allocate for it.
  if (t.info.frame_count > 0) t.rows.reserve(static_cast<size_t>(std::min<long>(t.info.frame_count, 1'000'000)));
  std::vector<AnyTracker> trackers;
  RepeatedFrames repeats(t.info.bit_depth);
  cv::Mat frame;
  try {
    while (reader->read(frame)) {
      if (frame.empty()) {  // there, but unreadable: lost for every target
        t.unreadable.push_back(static_cast<long>(t.rows.size()));
        for (AnyTracker& k : trackers) k.track(frame, false);
        t.rows.emplace_back(static_cast<size_t>(options.target_count()));
        t.repeated.push_back(false);
        if (progress) progress(static_cast<long>(t.rows.size()), t.info.frame_count);
        continue;
      }
      if (trackers.empty()) trackers = start_trackers(frame, options);
      const bool repeated = options.flag_repeated && repeats.next(own_buffers ? frame : frame.clone());
      std::vector<TrackPoint> row;
      row.reserve(trackers.size());
      for (AnyTracker& k : trackers) row.push_back(k.track(frame, repeated));
      t.rows.push_back(std::move(row));
      t.repeated.push_back(repeated);
      if (progress) progress(static_cast<long>(t.rows.size()), t.info.frame_count);
    }
  } catch (const FootageError& e) {
    if (!options.partial || t.rows.empty()) throw FootageError(e.what(), static_cast<long>(t.rows.size()));
    t.damage = e.what();
  }
  if (t.rows.empty()) throw FootageError("holds no frames", 0);
  if (trackers.empty()) throw FootageError("holds no frame that can be read", static_cast<long>(t.rows.size()));
  return t;
}

long Track::repeated_frames() const { return static_cast<long>(std::count(repeated.begin(), repeated.end(), true)); }

TargetSummary Track::summary(int target) const {
  TargetSummary s;
  for (size_t i = 0; i < rows.size(); ++i) {
    const TrackPoint& p = rows[i].at(static_cast<size_t>(target));
    if (p.found) {
      ++s.found;
      s.lowest_quality = std::min(s.lowest_quality, p.quality);
      if (p.quality < 0.9) ++s.below_0_9;
    } else if (!s.lost_runs.empty() && s.lost_runs.back().second + 1 == static_cast<long>(i)) {
      s.lost_runs.back().second = static_cast<long>(i);
    } else {
      s.lost_runs.emplace_back(static_cast<long>(i), static_cast<long>(i));
    }
  }
  return s;
}

std::string Track::brief_report(const std::string& prefix) const {
  std::ostringstream msg;
  msg << prefix << rows.size() << " frames at " << fps << " fps (" << info.fps_source << "), " << info.format;
  for (const std::string& note : info.notes) msg << "\n" << prefix << "note: " << note;
  if (!unreadable.empty()) {
    msg << "\n" << prefix << unreadable.size() << " frame(s) cannot be read (lost):";
    for (size_t i = 0; i < unreadable.size() && i < 8; ++i) msg << (i ? ", " : " ") << unreadable[i];
    if (unreadable.size() > 8) msg << ", ...";
  }
  if (const long n = repeated_frames()) {
    msg << "\n" << prefix << n << " frame(s) repeat the previous one (column repeated = 1; identify leaves them out):";
    for (size_t i = 0, shown = 0; i < repeated.size() && shown < 8; ++i)
      if (repeated[i]) msg << (shown++ ? ", " : " ") << i;
    if (n > 8) msg << ", ...";
  }
  for (int k = 0; k < target_count(); ++k) {
    const TargetSummary s = summary(k);
    msg << "\n" << prefix << "target " << k + 1 << ": found in " << s.found << " of " << rows.size() << " frames";
    if (s.found) msg << ", lowest quality " << s.lowest_quality << ", " << s.below_0_9 << " frames below 0.9";
    if (!s.lost_runs.empty()) {
      msg << "; lost in frames";
      for (size_t j = 0; j < s.lost_runs.size() && j < 8; ++j) {
        const auto& r = s.lost_runs[j];
        msg << (j ? ", " : " ") << r.first << (r.second > r.first ? "-" + std::to_string(r.second) : "");
      }
      if (s.lost_runs.size() > 8) msg << ", ... (" << s.lost_runs.size() << " runs)";
    }
  }
  return msg.str();
}

}  // namespace flexid::tracker
