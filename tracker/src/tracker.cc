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

TargetTracker::TargetTracker(const Detection& first, const TrackerOptions& options)
    : model_(first.model), opt_(options), last_(first.centre) {}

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
  const double q = model_correlation(frame, *c, model_);
  if (q < opt_.min_quality) return none;
  return {true, *c, q};
}

TrackPoint TargetTracker::track(const cv::Mat& frame) {
  const cv::Point2d pred = (last_found_ && have_velocity_) ? last_ + velocity_ : last_;
  const double speed = std::hypot(velocity_.x, velocity_.y);
  double search = std::min(opt_.max_search_px, 3.0 + 1.5 * speed);
  if (lost_ > 0) search = std::min(opt_.max_search_px, search + 4.0 * lost_);
  TrackPoint p;
  if (last_found_) {  // fast path: the centroid converges from a good prediction; else search
    const auto c = refine_centre(frame, pred, model_);
    if (c && cv::norm(*c - pred) < 2.0) {
      const double q = model_correlation(frame, *c, model_);
      if (q >= opt_.min_quality) p = {true, *c, q};
    }
  }
  if (!p.found) p = locate(frame, pred, search);
  if (!p.found && lost_ >= opt_.global_search_after && lost_ % 5 == 0) {
    p = locate(frame, {frame.cols / 2.0, frame.rows / 2.0}, std::max(frame.cols, frame.rows));
    // Continuity: only as far from where it was lost as it can have moved since.
    if (p.found && cv::norm(p.uv - last_) > 10.0 + 1.5 * std::max(2.0, max_speed_) * lost_) p = TrackPoint{};
  }
  if (p.found) {
    if (last_found_) {
      velocity_ = p.uv - last_;
      have_velocity_ = true;
      max_speed_ = std::max(max_speed_, cv::norm(velocity_));
    } else {
      velocity_ = {0, 0};
      have_velocity_ = false;
    }
    last_ = p.uv;
    last_found_ = true;
    lost_ = 0;
  } else {
    last_found_ = false;
    ++lost_;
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
    : opt_(options), patch_(patch_px | 1), last_(seed) {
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

TrackPoint PatchTracker::track(const cv::Mat& frame) {
  const cv::Point2d pred = (last_found_ && have_velocity_) ? last_ + velocity_ : last_;
  const double speed = std::hypot(velocity_.x, velocity_.y);
  double search = std::min(opt_.max_search_px, 3.0 + 1.5 * speed);
  if (lost_ > 0) search = std::min(opt_.max_search_px, search + 4.0 * lost_);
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
  if (p.found) {
    if (last_found_) {
      velocity_ = p.uv - last_;
      have_velocity_ = true;
    } else {
      velocity_ = {0, 0};
      have_velocity_ = false;
    }
    last_ = p.uv;
    last_found_ = true;
    lost_ = 0;
  } else {
    last_found_ = false;
    ++lost_;
  }
  return p;
}

}  // namespace flexid::tracker
