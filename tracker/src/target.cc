#include "flexid/tracker/target.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "grey.h"

namespace flexid::tracker {

namespace {

double sign_of(Polarity p) { return p == Polarity::dark ? -1.0 : 1.0; }

/// The float copy of frame(r), r inside the frame.
void roi_float(const cv::Mat& frame, const cv::Rect& r, cv::Mat1f& out) { grey_float(frame(r), out); }

bool inside(const cv::Mat& frame, const cv::Rect& r) {
  return r.x >= 0 && r.y >= 0 && r.x + r.width <= frame.cols && r.y + r.height <= frame.rows;
}

cv::Rect box_around(cv::Point2d c, double radius) {
  const int x0 = static_cast<int>(std::floor(c.x - radius)), y0 = static_cast<int>(std::floor(c.y - radius));
  const int x1 = static_cast<int>(std::ceil(c.x + radius)), y1 = static_cast<int>(std::ceil(c.y + radius));
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

float profile_at(const TargetModel& m, double d) {
  const double t = d / m.profile_step_px - 0.5;
  if (t <= 0) return m.profile.front();
  const size_t i = static_cast<size_t>(t);
  if (i + 1 >= m.profile.size()) return m.profile.back();
  const double f = t - static_cast<double>(i);
  return static_cast<float>((1 - f) * m.profile[i] + f * m.profile[i + 1]);
}

}  // namespace

double TargetModel::window_px() const { return radius_px + (ring ? 0.5 : 0.4) * (surround_px - radius_px); }
double TargetModel::background_inner_px() const {
  const double w = surround_px - radius_px;
  return ring ? std::min(std::max(radius_px + 0.4 * w, radius_px + 1.2), surround_px - 0.6) : radius_px + 0.55 * w;
}
double TargetModel::background_outer_px() const {
  const double w = surround_px - radius_px;
  return ring ? std::max(surround_px - 0.2 * w, background_inner_px() + 0.8) : surround_px;
}

std::optional<TargetModel> measure_target(const cv::Mat& frame, cv::Point2d c, Polarity polarity, double r_guess) {
  TargetModel m;
  m.polarity = polarity == Polarity::dark ? Polarity::dark : Polarity::light;
  const double sgn = sign_of(m.polarity);
  const double rmax = 3.0 * r_guess + 4.0;
  const cv::Rect box = box_around(c, rmax) & cv::Rect(0, 0, frame.cols, frame.rows);
  if (box.width < 3 || box.height < 3) return std::nullopt;
  cv::Mat1f f;
  roi_float(frame, box, f);
  const double step = m.profile_step_px;
  const size_t nb = static_cast<size_t>(std::ceil(rmax / step));
  std::vector<double> sum(nb, 0.0), cnt(nb, 0.0);
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x) {
      const double d = std::hypot(box.x + x - c.x, box.y + y - c.y);
      const size_t b = static_cast<size_t>(d / step);
      if (b < nb) sum[b] += f(y, x), cnt[b] += 1.0;
    }
  // Fill empty bins (small radii) from their neighbours.
  m.profile.assign(nb, 0.0f);
  double lastv = std::nan("");
  for (size_t i = 0; i < nb; ++i)
    if (cnt[i] > 0) {
      lastv = sum[i] / cnt[i];
      break;
    }
  if (std::isnan(lastv)) return std::nullopt;
  for (size_t i = 0; i < nb; ++i) {
    if (cnt[i] > 0) lastv = sum[i] / cnt[i];
    m.profile[i] = static_cast<float>(lastv);
  }
  auto q = [&](size_t i) { return sgn * m.profile[i]; };
  auto radius = [&](size_t i) { return (static_cast<double>(i) + 0.5) * step; };
  // Disk level: within 0.3 r of the centre (at least 1 px).
  double qc = 0;
  size_t nc = 0;
  for (size_t i = 0; i < nb && radius(i) < std::max(1.0, 0.3 * r_guess); ++i) qc += q(i), ++nc;
  qc /= static_cast<double>(std::max<size_t>(nc, 1));
  // Surround extreme beyond half the guessed radius.
  size_t is = nb - 1;
  double qs = 1e300;
  for (size_t i = 0; i < nb; ++i)
    if (radius(i) >= 0.5 * r_guess && q(i) < qs) qs = q(i), is = i;
  if (!(qc > qs)) return std::nullopt;
  // Disk edge: the first crossing of the mid level.
  const double mid = 0.5 * (qc + qs);
  size_t ie = 0;
  while (ie + 1 < nb && q(ie + 1) >= mid) ++ie;
  if (ie + 1 >= nb || ie >= is) return std::nullopt;
  const double r_edge = radius(ie) + step * (q(ie) - mid) / std::max(1e-9, q(ie) - q(ie + 1));
  // Far background and ring.
  const double far0 = std::max(radius(is) + 2.0, 0.75 * rmax);
  double qb = 0;
  size_t nbk = 0;
  for (size_t i = 0; i < nb; ++i)
    if (radius(i) >= far0) qb += q(i), ++nbk;
  m.radius_px = r_edge;
  if (nbk > 0 && (qb /= static_cast<double>(nbk)) - qs > 0.25 * (qc - qs) && radius(is) < 0.7 * rmax) {
    m.ring = true;
    const double mid2 = 0.5 * (qs + qb);
    size_t io = is;
    while (io + 1 < nb && q(io + 1) < mid2) ++io;
    m.surround_px = radius(io) + step * (mid2 - q(io)) / std::max(1e-9, q(io + 1) - q(io));
    m.contrast = qc - qs;
  } else {
    m.ring = false;
    m.surround_px = r_edge + std::max(3.0, r_edge);
    double s = 0;
    size_t n = 0;
    for (size_t i = 0; i < nb; ++i)
      if (radius(i) >= r_edge + 1.5 && radius(i) <= m.surround_px) s += q(i), ++n;
    if (n == 0) return std::nullopt;
    m.contrast = qc - s / static_cast<double>(n);
  }
  if (!(m.surround_px > m.radius_px + 1.0) || m.radius_px < 0.75) return std::nullopt;
  // The model patch, centred on its middle pixel.
  const int h = static_cast<int>(std::ceil(m.surround_px + 2.0));
  m.model.create(2 * h + 1, 2 * h + 1);
  for (int y = -h; y <= h; ++y)
    for (int x = -h; x <= h; ++x) m.model(y + h, x + h) = profile_at(m, std::hypot(x, y));
  return m;
}

std::optional<cv::Point2d> refine_centre(const cv::Mat& frame, cv::Point2d start, const TargetModel& m) {
  const double rw = m.window_px(), bi = m.background_inner_px(), bo = m.background_outer_px();
  const double reach = std::max(rw + 0.5, bo);
  const double sgn = sign_of(m.polarity);
  cv::Point2d c = start, anchor = start;
  cv::Rect box = box_around(anchor, reach + 3.0);
  if (!inside(frame, box)) return std::nullopt;
  cv::Mat1f f;
  roi_float(frame, box, f);
  for (int it = 0; it < 20; ++it) {
    if (std::abs(c.x - anchor.x) > 2.5 || std::abs(c.y - anchor.y) > 2.5) {
      anchor = c;
      box = box_around(anchor, reach + 3.0);
      if (!inside(frame, box)) return std::nullopt;
      roi_float(frame, box, f);
    }
    const int x0 = std::max(0, static_cast<int>(std::floor(c.x - reach)) - box.x);
    const int x1 = std::min(f.cols - 1, static_cast<int>(std::ceil(c.x + reach)) - box.x);
    const int y0 = std::max(0, static_cast<int>(std::floor(c.y - reach)) - box.y);
    const int y1 = std::min(f.rows - 1, static_cast<int>(std::ceil(c.y + reach)) - box.y);
    // Plane z = p0 + p1 dx + p2 dy over the background annulus.
    double a[6] = {0, 0, 0, 0, 0, 0}, b[3] = {0, 0, 0};  // a: s1 sx sy sxx sxy syy
    const double bi2 = bi * bi, bo2 = bo * bo, rw2 = (rw + 0.5) * (rw + 0.5);
    for (int y = y0; y <= y1; ++y) {
      const double dy = box.y + y - c.y;
      const float* row = f[y];
      for (int x = x0; x <= x1; ++x) {
        const double dx = box.x + x - c.x, d2 = dx * dx + dy * dy;
        if (d2 < bi2 || d2 > bo2) continue;
        const double z = row[x];
        a[0] += 1, a[1] += dx, a[2] += dy, a[3] += dx * dx, a[4] += dx * dy, a[5] += dy * dy;
        b[0] += z, b[1] += z * dx, b[2] += z * dy;
      }
    }
    if (a[0] < 6) return std::nullopt;
    const cv::Matx33d A(a[0], a[1], a[2], a[1], a[3], a[4], a[2], a[4], a[5]);
    cv::Vec3d p;
    if (!cv::solve(A, cv::Vec3d(b[0], b[1], b[2]), p, cv::DECOMP_CHOLESKY)) return std::nullopt;
    double sw = 0, swx = 0, swy = 0;
    for (int y = y0; y <= y1; ++y) {
      const double dy = box.y + y - c.y;
      const float* row = f[y];
      for (int x = x0; x <= x1; ++x) {
        const double dx = box.x + x - c.x, d2 = dx * dx + dy * dy;
        if (d2 > rw2) continue;
        const double win = std::min(1.0, rw + 0.5 - std::sqrt(d2));
        const double w = win * sgn * (row[x] - (p[0] + p[1] * dx + p[2] * dy));
        sw += w, swx += w * dx, swy += w * dy;
      }
    }
    if (!(sw > 0)) return std::nullopt;
    const cv::Point2d shift(swx / sw, swy / sw);
    c += shift;
    if (std::abs(c.x - start.x) > reach || std::abs(c.y - start.y) > reach) return std::nullopt;
    if (shift.dot(shift) < 1e-8) break;
  }
  return c;
}

double model_correlation(const cv::Mat& frame, cv::Point2d c, const TargetModel& m, cv::Point2d streak) {
  const int h = m.model.rows / 2;
  const int cx = static_cast<int>(std::lround(c.x)), cy = static_cast<int>(std::lround(c.y));
  const cv::Rect box(cx - h, cy - h, 2 * h + 1, 2 * h + 1);
  if (!inside(frame, box)) return 0.0;
  cv::Mat1f f;
  roi_float(frame, box, f);
  const int k = std::min(16, static_cast<int>(std::ceil(cv::norm(streak))) + 1);
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  const double n = static_cast<double>(box.area());
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x) {
      const double a = f(y, x), dx = box.x + x - c.x, dy = box.y + y - c.y;
      double b;
      if (k == 1) {
        b = profile_at(m, std::sqrt(dx * dx + dy * dy));
      } else {  // the mean over the streak
        b = 0;
        for (int j = 0; j < k; ++j) {
          const double s = static_cast<double>(j) / (k - 1) - 0.5;
          const double ex = dx - s * streak.x, ey = dy - s * streak.y;
          b += profile_at(m, std::sqrt(ex * ex + ey * ey));
        }
        b /= k;
      }
      sa += a, sb += b, saa += a * a, sbb += b * b, sab += a * b;
    }
  const double va = saa - sa * sa / n, vb = sbb - sb * sb / n, cab = sab - sa * sb / n;
  if (!(va > 0 && vb > 0)) return 0.0;
  return std::clamp(cab / std::sqrt(va * vb), 0.0, 1.0);
}

namespace {

struct Candidate {
  Detection d;
  bool ok = false;
};

/// The difference of Gaussians (sigma 1 minus a wide sigma) over the ROI: blobs of either sign.
cv::Mat1f band_pass(const cv::Mat& frame, const cv::Rect& roi) {
  cv::Mat1f f, s1, bg;
  roi_float(frame, roi, f);
  cv::GaussianBlur(f, s1, cv::Size(), 1.0);
  const double sbg = std::max(8.0, std::min(roi.width, roi.height) / 16.0);
  // The wide blur on a copy reduced k times (its detail is not needed), then enlarged back.
  const int k = std::max(1, static_cast<int>(sbg / 4.0));
  cv::Mat1f small;
  cv::resize(f, small, cv::Size((f.cols + k - 1) / k, (f.rows + k - 1) / k), 0, 0, cv::INTER_AREA);
  cv::GaussianBlur(small, small, cv::Size(), sbg / k);
  cv::resize(small, bg, f.size(), 0, 0, cv::INTER_LINEAR);
  return s1 - bg;
}

void candidates_in(const cv::Mat& frame, const cv::Rect& roi, const cv::Mat1f& band, Polarity pol, const DetectOptions& o,
                   double max_r, std::vector<Detection>& out) {
  cv::Mat1f dog = band * sign_of(pol);
  double mx = 0;
  cv::minMaxLoc(dog, nullptr, &mx);
  if (!(mx > 0)) return;
  for (double t : {0.25, 0.5, 0.75}) {
    cv::Mat bin = dog > t * mx, labels, stats, cents;
    const int n = cv::connectedComponentsWithStats(bin, labels, stats, cents, 8, CV_32S);
    int tried = 0;
    for (int i = 1; i < n && tried < 200; ++i) {
      const int area = stats.at<int>(i, cv::CC_STAT_AREA), w = stats.at<int>(i, cv::CC_STAT_WIDTH),
                h = stats.at<int>(i, cv::CC_STAT_HEIGHT);
      if (area < std::max(3.0, 0.5 * M_PI * o.min_radius_px * o.min_radius_px) || area > M_PI * max_r * max_r) continue;
      if (w > 2.5 * h || h > 2.5 * w || area < 0.45 * w * h) continue;
      ++tried;
      const cv::Point2d c0(roi.x + cents.at<double>(i, 0), roi.y + cents.at<double>(i, 1));
      double rg = std::max(o.min_radius_px, std::sqrt(area / M_PI));
      auto m = measure_target(frame, c0, pol, rg);
      if (!m) continue;
      auto c = refine_centre(frame, c0, *m);
      if (!c) continue;
      m = measure_target(frame, *c, pol, std::max(rg, m->radius_px));
      if (!m || m->radius_px < o.min_radius_px || m->radius_px > max_r) continue;
      c = refine_centre(frame, *c, *m);
      if (!c) continue;
      const double q = model_correlation(frame, *c, *m);
      if (q < 0.85) continue;
      Detection d;
      d.centre = *c;
      d.quality = q;
      d.model = *m;
      d.score = (m->ring ? 1e9 : 0.0) + q * m->contrast;
      out.push_back(d);
    }
  }
}

std::vector<Detection> all_candidates(const cv::Mat& frame, cv::Rect roi, const DetectOptions& o) {
  const cv::Rect full(0, 0, frame.cols, frame.rows);
  roi = roi.area() > 0 ? (roi & full) : full;
  std::vector<Detection> all;
  if (roi.width < 8 || roi.height < 8) return all;
  const double max_r = o.max_radius_px > 0 ? o.max_radius_px : 0.25 * std::min(frame.cols, frame.rows);
  const cv::Mat1f band = band_pass(frame, roi);
  if (o.polarity != Polarity::dark) candidates_in(frame, roi, band, Polarity::light, o, max_r, all);
  if (o.polarity != Polarity::light) candidates_in(frame, roi, band, Polarity::dark, o, max_r, all);
  std::sort(all.begin(), all.end(), [](const Detection& a, const Detection& b) { return a.score > b.score; });
  std::vector<Detection> kept;
  for (const Detection& d : all) {
    bool dup = false;
    for (const Detection& k : kept)
      if (cv::norm(d.centre - k.centre) < std::max(2.0, 0.5 * k.model.radius_px)) dup = true;
    if (!dup) kept.push_back(d);
  }
  return kept;
}

}  // namespace

std::vector<Detection> detect_targets(const cv::Mat& frame, const DetectOptions& o) {
  CV_Assert(frame.channels() == 1 || frame.channels() == 3 || frame.channels() == 4);
  std::vector<Detection> result;
  if (!o.seeds.empty()) {
    for (const cv::Point2d& s : o.seeds) {
      const double half = o.max_radius_px > 0 ? 3.0 * o.max_radius_px : 60.0;
      cv::Rect r = box_around(s, half);
      if (o.roi.area() > 0) r &= o.roi;
      const auto cands = all_candidates(frame, r, o);
      const Detection* best = nullptr;
      for (const Detection& d : cands)
        if (cv::norm(d.centre - s) <= std::max(3.0, 1.5 * d.model.surround_px) &&
            (!best || cv::norm(d.centre - s) < cv::norm(best->centre - s)))
          best = &d;
      if (!best) return {};
      result.push_back(*best);
    }
    return result;
  }
  auto cands = all_candidates(frame, o.roi, o);
  if (cands.size() > static_cast<size_t>(std::max(o.count, 0))) cands.resize(static_cast<size_t>(std::max(o.count, 0)));
  std::sort(cands.begin(), cands.end(), [](const Detection& a, const Detection& b) {
    return a.centre.x != b.centre.x ? a.centre.x < b.centre.x : a.centre.y < b.centre.y;
  });
  return cands;
}

}  // namespace flexid::tracker
