#include "flexid/tracker/tracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "grey.h"

namespace flexid::tracker {

namespace {
cv::Rect search_rect(cv::Point2d p, double search, int half, const cv::Mat& frame) {
  const int r = static_cast<int>(std::ceil(search)) + half + 1;
  const int cx = static_cast<int>(std::lround(p.x)), cy = static_cast<int>(std::lround(p.y));
  return cv::Rect(cx - r, cy - r, 2 * r + 1, 2 * r + 1) & cv::Rect(0, 0, frame.cols, frame.rows);
}
}  // namespace

// v: the motion per frame over the last interval (dt0 frames); a: its change per frame, from the
// interval before (dt1 frames). Predicting g frames past the last find (the exposure-centred
// velocity v holds at t0 - dt0/2): p0 + g v + a g (g + dt0) / 2.
cv::Point2d MotionPredictor::predict() const {
  if (lost_ > 0 || run_ < 2) return p_[0];
  const double g = gap_;
  const cv::Point2d v = (p_[0] - p_[1]) * (1.0 / dt_[0]);
  if (run_ < 3) return p_[0] + g * v;
  const cv::Point2d a = (v - (p_[1] - p_[2]) * (1.0 / dt_[1])) * (2.0 / (dt_[0] + dt_[1]));
  return p_[0] + g * v + a * (0.5 * g * (g + dt_[0]));
}

double MotionPredictor::search_px(const TrackerOptions& o) const {
  double r = o.unknown_motion_px;
  if (run_ >= 2) {
    const double g = gap_;
    const cv::Point2d v = (p_[0] - p_[1]) * (1.0 / dt_[0]);
    const cv::Point2d a =
        run_ >= 3 ? (v - (p_[1] - p_[2]) * (1.0 / dt_[1])) * (2.0 / (dt_[0] + dt_[1])) : cv::Point2d(0, 0);
    r = 3.0 + 1.5 * (g * cv::norm(v) + 0.5 * g * (g + dt_[0]) * cv::norm(a));
  }
  return std::min(o.max_search_px, r + 4.0 * lost_);
}

void MotionPredictor::found(cv::Point2d p) {
  if (lost_ == 0 && run_ > 0) max_speed_ = std::max(max_speed_, cv::norm(p - p_[0]) / gap_);
  run_ = lost_ == 0 ? run_ + 1 : 1;
  lost_ = 0;
  p_[2] = p_[1], p_[1] = p_[0], p_[0] = p;
  dt_[1] = dt_[0], dt_[0] = gap_;
  gap_ = 1;
}

double TargetTracker::quality(const cv::Mat& frame, cv::Point2d c) const {
  const double q = model_correlation(frame, c, model_);
  const cv::Point2d v = motion_.last_found() ? c - motion_.last() : cv::Point2d(0, 0);
  if (q >= 0.9 || cv::norm(v) < 2.0) return q;
  double best = q;  // motion blur: the streak is the travel over an unknown part of the frame interval
  for (double part : {0.25, 0.5, 1.0}) best = std::max(best, model_correlation(frame, c, model_, part * v));
  return best;
}

TargetTracker::TargetTracker(const Detection& first, const TrackerOptions& options)
    : model_(first.model), opt_(options), motion_(first.centre) {}

TrackPoint TargetTracker::locate(const cv::Mat& frame, cv::Point2d pred, double search) {
  TrackPoint none;
  const int h = model_.model.rows / 2;
  const cv::Rect r = search_rect(pred, search, h, frame);
  if (r.width < model_.model.cols || r.height < model_.model.rows) return none;
  grey_float(frame(r), roi_f_);
  cv::matchTemplate(roi_f_, model_.model, response_, cv::TM_CCOEFF_NORMED);
  double best = 0;
  cv::Point loc;
  cv::minMaxLoc(response_, nullptr, &best, nullptr, &loc);
  if (!(best >= 0.8 * opt_.min_quality)) return none;
  const cv::Point2d c0(r.x + loc.x + h, r.y + loc.y + h);
  const auto c = refine_centre(frame, c0, model_);
  if (!c || cv::norm(*c - c0) > 2.0) return none;
  const double q = quality(frame, *c);
  if (q < opt_.min_quality) return none;
  return {true, *c, q};
}

TrackPoint TargetTracker::track(const cv::Mat& frame, bool repeated) {
  if (frame.empty()) {  // a frame that cannot be read: lost
    motion_.lost();
    return {};
  }
  if (repeated && motion_.last_found()) {  // the previous image again: measured where it was, no motion learnt
    TrackPoint p;
    const auto c = refine_centre(frame, motion_.last(), model_);
    if (c && cv::norm(*c - motion_.last()) < 2.0) {
      const double q = model_correlation(frame, *c, model_);
      if (q >= opt_.min_quality) p = {true, *c, q};
    }
    motion_.skip();
    return p;
  }
  const cv::Point2d pred = motion_.predict();
  TrackPoint p;
  if (motion_.last_found()) {  // fast path: the centroid converges from a good prediction; else search
    const auto c = refine_centre(frame, pred, model_);
    if (c && cv::norm(*c - pred) < 2.0) {
      const double q = quality(frame, *c);
      if (q >= opt_.min_quality) p = {true, *c, q};
    }
  }
  if (!p.found) p = locate(frame, pred, motion_.search_px(opt_));
  const int lost = motion_.lost_frames();
  if (!p.found && lost >= opt_.global_search_after && lost % 5 == 0) {
    p = locate(frame, {frame.cols / 2.0, frame.rows / 2.0}, std::max(frame.cols, frame.rows));
    // Continuity: only as far from where it was lost as it can have moved since.
    if (p.found && cv::norm(p.uv - motion_.last()) > 10.0 + 1.5 * std::max(2.0, motion_.max_speed()) * lost) p = TrackPoint{};
  }
  if (p.found) {
    motion_.found(p.uv);
  } else {
    motion_.lost();
  }
  return p;
}

// ---- PatchTracker ---------------------------------------------------------------------------------

namespace {
/// Zero mean, unit variance; false for a flat patch.
bool normalise(cv::Mat1f& m) {
  cv::Scalar mean, sd;
  cv::meanStdDev(m, mean, sd);
  if (!(sd[0] > 1e-6)) return false;
  m = (m - mean[0]) / sd[0];
  return true;
}
}  // namespace

PatchTracker::PatchTracker(const cv::Mat& first, cv::Point2d seed, int patch_px, const TrackerOptions& options)
    : opt_(options), patch_(patch_px | 1), motion_(seed) {
  if (patch_ < 5) throw std::invalid_argument("the template patch must be at least 5 px");
  const int h = patch_ / 2;
  if (seed.x - h - 2 < 0 || seed.y - h - 2 < 0 || seed.x + h + 2 > first.cols - 1 || seed.y + h + 2 > first.rows - 1)
    throw std::invalid_argument("the template patch around the seed leaves the frame");
  cv::Mat1f f;
  grey_float(first, f);
  cv::Mat1f big;
  cv::getRectSubPix(f, cv::Size(patch_ + 2, patch_ + 2), seed, big, CV_32F);
  tmpl_ = big(cv::Rect(1, 1, patch_, patch_)).clone();
  cv::Scalar mean, sd;
  cv::meanStdDev(tmpl_, mean, sd);
  if (!(sd[0] > 1e-6)) throw std::invalid_argument("the template patch around the seed has no texture");
  big = (big - mean[0]) / sd[0];
  tmpl_ = big(cv::Rect(1, 1, patch_, patch_)).clone();
  gx_.create(patch_, patch_);
  gy_.create(patch_, patch_);
  double hxx = 0, hxy = 0, hyy = 0;
  for (int y = 0; y < patch_; ++y)
    for (int x = 0; x < patch_; ++x) {
      gx_(y, x) = 0.5f * (big(y + 1, x + 2) - big(y + 1, x));
      gy_(y, x) = 0.5f * (big(y + 2, x + 1) - big(y, x + 1));
      hxx += gx_(y, x) * gx_(y, x), hxy += gx_(y, x) * gy_(y, x), hyy += gy_(y, x) * gy_(y, x);
    }
  const double det = hxx * hyy - hxy * hxy;
  if (!(det > 2e-3 * (hxx + hyy) * (hxx + hyy)))  // lambda_min / lambda_max below ~0.002
    throw std::invalid_argument("the template patch around the seed has texture in one direction only");
  hessian_inv_ = cv::Matx22d(hyy, -hxy, -hxy, hxx) * (1.0 / det);
}

TrackPoint PatchTracker::measure(const cv::Mat& frame, cv::Point2d pred, double search) const {
  TrackPoint p;
  const int h = patch_ / 2;
  const cv::Rect r = search_rect(pred, search + 2, h, frame);
  if (r.width >= patch_ + 4 && r.height >= patch_ + 4) {
    cv::Mat1f f, resp;
    grey_float(frame(r), f);
    cv::matchTemplate(f, tmpl_, resp, cv::TM_CCOEFF_NORMED);
    double best = 0;
    cv::Point loc;
    cv::minMaxLoc(resp, nullptr, &best, nullptr, &loc);
    if (best >= 0.8 * opt_.min_quality) {
      cv::Point2d c(loc.x + h, loc.y + h);  // in ROI coordinates
      cv::Mat1f w;
      bool ok = true;
      double ncc = 0;
      for (int it = 0; it < 30 && ok; ++it) {
        if (c.x - h < 1 || c.y - h < 1 || c.x + h > f.cols - 2 || c.y + h > f.rows - 2) {
          ok = false;
          break;
        }
        cv::getRectSubPix(f, cv::Size(patch_, patch_), c, w, CV_32F);
        if (!normalise(w)) {
          ok = false;
          break;
        }
        double bx = 0, by = 0, s = 0;
        for (int y = 0; y < patch_; ++y)
          for (int x = 0; x < patch_; ++x) {
            const double e = w(y, x) - tmpl_(y, x);
            bx += gx_(y, x) * e, by += gy_(y, x) * e;
            s += w(y, x) * tmpl_(y, x);
          }
        ncc = s / (patch_ * patch_);
        const cv::Vec2d d = hessian_inv_ * cv::Vec2d(bx, by);
        c -= cv::Point2d(d[0], d[1]);
        if (d.dot(d) < 1e-8) break;
      }
      const cv::Point2d uv(r.x + c.x, r.y + c.y);
      if (ok && ncc >= opt_.min_quality && cv::norm(uv - cv::Point2d(r.x + loc.x + h, r.y + loc.y + h)) < 2.0)
        p = {true, uv, std::clamp(ncc, 0.0, 1.0)};
    }
  }
  return p;
}

TrackPoint PatchTracker::track(const cv::Mat& frame, bool repeated) {
  if (frame.empty()) {  // a frame that cannot be read: lost
    motion_.lost();
    return {};
  }
  if (repeated && motion_.last_found()) {  // the previous image again: measured where it was, no motion learnt
    const TrackPoint p = measure(frame, motion_.last(), 3.0);
    motion_.skip();
    return p;
  }
  const TrackPoint p = measure(frame, motion_.predict(), motion_.search_px(opt_));
  if (p.found) {
    motion_.found(p.uv);
  } else {
    motion_.lost();
  }
  return p;
}

}  // namespace flexid::tracker
