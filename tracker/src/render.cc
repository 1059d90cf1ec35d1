#include "flexid/tracker/render.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace flexid::tracker {

namespace {

// splitmix64: a small, fully specified generator, so that the noise is the same on every platform
// (std::normal_distribution is not specified bit for bit).
struct SplitMix64 {
  uint64_t state;
  uint64_t next() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in (0, 1].
  double uniform() { return (static_cast<double>(next() >> 11) + 1.0) * (1.0 / 9007199254740992.0); }
};

double distance_to_segment(double px, double py, const cv::Point2d& a, const cv::Point2d& b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0.0 ? ((px - a.x) * dx + (py - a.y) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = px - (a.x + t * dx), ey = py - (a.y + t * dy);
  return std::sqrt(ex * ex + ey * ey);
}

// Signed distance to a polygon's boundary, negative inside (even-odd rule).
double polygon_signed_distance(double px, double py, const std::vector<cv::Point2d>& poly) {
  double d = std::numeric_limits<double>::infinity();
  bool inside = false;
  const size_t n = poly.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const cv::Point2d& a = poly[j];
    const cv::Point2d& b = poly[i];
    d = std::min(d, distance_to_segment(px, py, a, b));
    if ((b.y > py) != (a.y > py) && px < (a.x - b.x) * (py - b.y) / (a.y - b.y) + b.x) inside = !inside;
  }
  return inside ? -d : d;
}

// One row of samples at height py, x = (i0 + k + 1/2) / S - 1/2 (k = 0 .. count - 1, the grid of
// FrameRenderer::sample_position without a lens): calls cover(k, signed distance) for every sample
// within `margin` of the boundary, and cover(k, -margin) for the samples inside farther from it
// (outside farther from it is left alone). The same values as polygon_signed_distance wherever
// |distance| < margin: an edge nearer than the margin has the sample within the margin of its line
// and of its bounding box, and the even-odd crossings are the same.
template <typename Cover>
void polygon_row(const std::vector<cv::Point2d>& poly, double py, int i0, int S, int count, double margin,
                 const Cover& cover) {
  struct Near {
    size_t j, i;    // the edge poly[j] -> poly[i]
    double lo, hi;  // the samples' x within the margin of its line and bounding box
  };
  thread_local std::vector<double> crossings;
  thread_local std::vector<Near> near;
  crossings.clear();
  near.clear();
  const size_t n = poly.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const cv::Point2d& a = poly[j];
    const cv::Point2d& b = poly[i];
    if ((b.y > py) != (a.y > py)) crossings.push_back((a.x - b.x) * (py - b.y) / (a.y - b.y) + b.x);
    if (py < std::min(a.y, b.y) - margin || py > std::max(a.y, b.y) + margin) continue;
    double lo = std::min(a.x, b.x) - margin, hi = std::max(a.x, b.x) + margin;
    // |n . (x - a)| <= margin with n the unit normal of the line: an interval of x unless horizontal.
    const double ex = b.x - a.x, ey = b.y - a.y, len = std::hypot(ex, ey);
    if (len > 0.0 && std::abs(ey) > 1e-12 * len) {
      const double nx = -ey / len, ny = ex / len, c = ny * (py - a.y) - nx * a.x;  // n . (x - a) = nx x + c
      const double x1 = (-margin - c) / nx, x2 = (margin - c) / nx;
      lo = std::max(lo, std::min(x1, x2) - 1e-9);
      hi = std::min(hi, std::max(x1, x2) + 1e-9);
    }
    if (lo <= hi) near.push_back({j, i, lo, hi});
  }
  std::sort(crossings.begin(), crossings.end());
  size_t passed = 0;  // crossings at or left of x
  for (int k = 0; k < count; ++k) {
    const double x = (i0 + k + 0.5) / S - 0.5;
    while (passed < crossings.size() && crossings[passed] <= x) ++passed;
    const bool inside = (crossings.size() - passed) % 2 == 1;
    double d = std::numeric_limits<double>::infinity();
    for (const Near& e : near)
      if (x >= e.lo && x <= e.hi) d = std::min(d, distance_to_segment(x, py, poly[e.j], poly[e.i]));
    if (d < margin) {
      cover(k, inside ? -d : d);
    } else if (inside) {
      cover(k, -margin);
    }
  }
}

}  // namespace

void RenderOptions::validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (size.width < 8 || size.height < 8 || size.width > 8192 || size.height > 8192)
    bad("the frame size must be 8 to 8192 pixels each way");
  if (supersample < 1 || supersample > 16) bad("supersample must be 1 to 16");
  if (!(background_level >= 0.0 && background_level <= 1.0)) bad("background level must be in [0, 1]");
  if (!(std::isfinite(background_gradient) && std::isfinite(background_gradient_v) && vignette >= 0.0 && vignette < 1.0))
    bad("background gradients must be finite and the vignette in [0, 1)");
  if (!(read_noise >= 0.0 && shot_noise >= 0.0 && read_noise < 1.0 && shot_noise < 1.0))
    bad("noise must be in [0, 1) of full scale");
  if (!(flicker_amplitude >= 0.0 && flicker_amplitude < 1.0 && flicker_hz >= 0.0))
    bad("flicker amplitude must be in [0, 1) and its frequency not negative");
  if (!(std::isfinite(k1) && std::isfinite(k2) && std::abs(k1) < 1.0 && std::abs(k2) < 1.0 && focal_px >= 0.0))
    bad("distortion k1, k2 must be in (-1, 1) and focal_px not negative");
  if (bit_depth != 8 && bit_depth != 16) bad("bit depth must be 8 or 16");
}

FrameRenderer::FrameRenderer(const RenderOptions& options) : options_(options) {
  options_.validate();
  S_ = options_.supersample;
  W_ = options_.size.width * S_;
  H_ = options_.size.height * S_;
  const bool distorted = options_.k1 != 0.0 || options_.k2 != 0.0;
  if (distorted) {
    map_u_.create(H_, W_, CV_32F);
    map_v_.create(H_, W_, CV_32F);
  }
  background_ss_.create(H_, W_, CV_32F);
  const double w = options_.size.width, h = options_.size.height;
  const double half_diag2 = 0.25 * (w * w + h * h);
  for (int j = 0; j < H_; ++j) {
    float* bg = background_ss_.ptr<float>(j);
    for (int i = 0; i < W_; ++i) {
      const double u = (i + 0.5) / S_ - 0.5, v = (j + 0.5) / S_ - 0.5;
      const double du = u - 0.5 * (w - 1), dv = v - 0.5 * (h - 1);
      const double rho2 = (du * du + dv * dv) / half_diag2;
      bg[i] = static_cast<float>(options_.background_level *
                                 (1.0 + options_.background_gradient * (u / w - 0.5) -
                                  options_.background_gradient_v * (v / h - 0.5)) *
                                 (1.0 - options_.vignette * rho2));
      if (distorted) {
        const cv::Point2d p = undistort({u, v});
        map_u_.at<float>(j, i) = static_cast<float>(p.x);
        map_v_.at<float>(j, i) = static_cast<float>(p.y);
      }
    }
  }
  background_.create(options_.size, CV_64F);
  for (int y = 0; y < options_.size.height; ++y)
    for (int x = 0; x < options_.size.width; ++x) {
      double s = 0.0;
      for (int b = 0; b < S_; ++b)
        for (int a = 0; a < S_; ++a) s += background_ss_.at<float>(y * S_ + b, x * S_ + a);
      background_.at<double>(y, x) = s / (S_ * S_);
    }
  diff_ = cv::Mat::zeros(H_, W_, CV_32F);
  cover_ = cv::Mat::zeros(H_, W_, CV_32F);
  acc_ = cv::Mat::zeros(H_, W_, CV_32F);
}

cv::Matx33d FrameRenderer::camera_matrix() const {
  const double f = options_.focal_px > 0.0 ? options_.focal_px : options_.size.width;
  return {f, 0.0, 0.5 * (options_.size.width - 1), 0.0, f, 0.5 * (options_.size.height - 1), 0.0, 0.0, 1.0};
}

cv::Point2d FrameRenderer::distort(const cv::Point2d& p) const {
  if (options_.k1 == 0.0 && options_.k2 == 0.0) return p;
  const cv::Matx33d K = camera_matrix();
  const double x = (p.x - K(0, 2)) / K(0, 0), y = (p.y - K(1, 2)) / K(1, 1);
  const double r2 = x * x + y * y, g = 1.0 + options_.k1 * r2 + options_.k2 * r2 * r2;
  return {K(0, 2) + K(0, 0) * x * g, K(1, 2) + K(1, 1) * y * g};
}

cv::Point2d FrameRenderer::undistort(const cv::Point2d& p) const {
  if (options_.k1 == 0.0 && options_.k2 == 0.0) return p;
  const cv::Matx33d K = camera_matrix();
  const double xd = (p.x - K(0, 2)) / K(0, 0), yd = (p.y - K(1, 2)) / K(1, 1);
  // Fixed point x = x_d / g(|x|^2): contracts for the mild distortion of a measuring lens.
  double x = xd, y = yd;
  for (int it = 0; it < 30; ++it) {
    const double r2 = x * x + y * y, g = 1.0 + options_.k1 * r2 + options_.k2 * r2 * r2;
    x = xd / g;
    y = yd / g;
  }
  return {K(0, 2) + K(0, 0) * x, K(1, 2) + K(1, 1) * y};
}

cv::Point2d FrameRenderer::sample_position(int i, int j) const {
  if (map_u_.empty()) return {(i + 0.5) / S_ - 0.5, (j + 0.5) / S_ - 0.5};
  return {map_u_.at<float>(j, i), map_v_.at<float>(j, i)};
}

FrameRenderer::Box FrameRenderer::clip_box(const std::vector<cv::Point2d>& points, double margin) const {
  double u0 = std::numeric_limits<double>::infinity(), v0 = u0, u1 = -u0, v1 = -u0;
  for (const cv::Point2d& q : points) {
    const cv::Point2d p = distort(q);
    u0 = std::min(u0, p.x);
    u1 = std::max(u1, p.x);
    v0 = std::min(v0, p.y);
    v1 = std::max(v1, p.y);
  }
  // Distortion bends straight edges: allow for the bulge between vertices.
  if (!map_u_.empty()) margin += 1.0 + 0.01 * std::max(u1 - u0, v1 - v0);
  auto lo = [&](double x, int n) { return std::clamp(static_cast<int>(std::floor((x + 0.5) * S_ - 0.5)), 0, n); };
  auto hi = [&](double x, int n) { return std::clamp(static_cast<int>(std::ceil((x + 0.5) * S_ - 0.5)) + 1, 0, n); };
  if (!(std::isfinite(u0) && std::isfinite(u1) && std::isfinite(v0) && std::isfinite(v1))) return {0, 0, 0, 0};
  return {lo(u0 - margin, W_), lo(v0 - margin, H_), hi(u1 + margin, W_), hi(v1 + margin, H_)};
}

void FrameRenderer::draw_scene(const RenderScene& scene, std::vector<Box>* touched) const {
  const double S = S_;
  // Blend colour c into the difference image with coverage a: D = D (1 - a) + a (c - B).
  auto blend = [&](int i, int j, double a, double colour) {
    if (a <= 0.0) return;
    float& d = diff_.at<float>(j, i);
    d = static_cast<float>(d * (1.0 - a) + a * (colour - background_ss_.at<float>(j, i)));
  };
  auto coverage = [&](double signed_distance_px) { return std::clamp(0.5 - signed_distance_px * S, 0.0, 1.0); };

  auto draw_polygons = [&](const std::vector<RenderPolygon>& polygons) {
    for (const RenderPolygon& poly : polygons) {
      if (poly.points_px.size() < 3) continue;
      const Box b = clip_box(poly.points_px, 1.0);
      if (map_u_.empty()) {
        // Samples on a regular grid: a scanline per row, exact distances only near the boundary
        // (beyond 1 / (2 S) px the coverage is exactly 0 or 1).
        for (int j = b.y0; j < b.y1; ++j) {
          polygon_row(poly.points_px, sample_position(b.x0, j).y, b.x0, S_, b.x1 - b.x0, 0.5 / S + 1e-6,
                      [&](int k, double d) { blend(b.x0 + k, j, coverage(d), poly.intensity); });
        }
      } else {
        for (int j = b.y0; j < b.y1; ++j)
          for (int i = b.x0; i < b.x1; ++i) {
            const cv::Point2d p = sample_position(i, j);
            blend(i, j, coverage(polygon_signed_distance(p.x, p.y, poly.points_px)), poly.intensity);
          }
      }
      touched->push_back(b);
    }
  };
  draw_polygons(scene.polygons);
  for (const RenderPolyline& line : scene.polylines) {
    const std::vector<cv::Point2d>& pts = line.points_px;
    const double half = 0.5 * line.width_px;
    std::vector<Box> boxes;
    const size_t segments = pts.size() <= 1 ? pts.size() : pts.size() - 1;  // one point: a dot
    for (size_t k = 0; k < segments; ++k) {
      const cv::Point2d& a = pts[k];
      const cv::Point2d& c = pts[std::min(k + 1, pts.size() - 1)];
      const Box b = clip_box({a, c}, half + 1.0);
      for (int j = b.y0; j < b.y1; ++j)
        for (int i = b.x0; i < b.x1; ++i) {
          const cv::Point2d p = sample_position(i, j);
          const double cov = coverage(distance_to_segment(p.x, p.y, a, c) - half);
          float& prev = cover_.at<float>(j, i);
          // Coverage of the union of segments is the largest one; blend only the increase:
          // (1 - a_new) = (1 - a_prev)(1 - a_step).
          if (cov > prev) {
            const double step = prev < 1.0f ? (cov - prev) / (1.0 - prev) : 0.0;
            blend(i, j, step, line.intensity);
            prev = static_cast<float>(cov);
          }
        }
      boxes.push_back(b);
    }
    for (const Box& b : boxes) {
      cover_(cv::Rect(b.x0, b.y0, std::max(0, b.x1 - b.x0), std::max(0, b.y1 - b.y0))).setTo(0.0f);
      touched->push_back(b);
    }
  }
  for (const RenderTarget& t : scene.targets) {
    const Box b = clip_box({t.centre_px}, std::max(t.outer_radius_px, t.inner_radius_px) + 1.0);
    for (int j = b.y0; j < b.y1; ++j)
      for (int i = b.x0; i < b.x1; ++i) {
        const cv::Point2d p = sample_position(i, j);
        const double r = std::hypot(p.x - t.centre_px.x, p.y - t.centre_px.y);
        if (t.outer_radius_px > t.inner_radius_px) blend(i, j, coverage(r - t.outer_radius_px), t.ring_intensity);
        blend(i, j, coverage(r - t.inner_radius_px), t.disk_intensity);
      }
    touched->push_back(b);
  }
  draw_polygons(scene.overlays);
}

cv::Mat FrameRenderer::render_exact(const std::vector<RenderScene>& exposure) const {
  cv::Mat frame = background_.clone();
  if (exposure.empty()) return frame;
  std::vector<Box> all;
  for (const RenderScene& scene : exposure) {
    std::vector<Box> touched;
    draw_scene(scene, &touched);
    // Move this instant's difference into the exposure's sum, region by region; a region already
    // moved is zero, so overlapping boxes add nothing twice.
    for (const Box& b : touched) {
      if (b.x1 <= b.x0 || b.y1 <= b.y0) continue;
      const cv::Rect r(b.x0, b.y0, b.x1 - b.x0, b.y1 - b.y0);
      acc_(r) += diff_(r);
      diff_(r).setTo(0.0f);
      all.push_back(b);
    }
  }
  if (all.empty()) return frame;
  // Box-average the sum into pixels over the union of touched regions, then clear it.
  int x0 = W_, y0 = H_, x1 = 0, y1 = 0;
  for (const Box& b : all) {
    x0 = std::min(x0, b.x0);
    y0 = std::min(y0, b.y0);
    x1 = std::max(x1, b.x1);
    y1 = std::max(y1, b.y1);
  }
  const int px0 = x0 / S_, py0 = y0 / S_, px1 = (x1 + S_ - 1) / S_, py1 = (y1 + S_ - 1) / S_;
  const double scale = 1.0 / (static_cast<double>(S_) * S_ * exposure.size());
  for (int y = py0; y < py1; ++y) {
    double* out = frame.ptr<double>(y);
    for (int x = px0; x < px1; ++x) {
      double s = 0.0;
      for (int b = 0; b < S_; ++b) {
        const float* row = acc_.ptr<float>(y * S_ + b) + x * S_;
        for (int a = 0; a < S_; ++a) s += row[a];
      }
      out[x] += s * scale;
    }
  }
  acc_(cv::Rect(px0 * S_, py0 * S_, (px1 - px0) * S_, (py1 - py0) * S_)).setTo(0.0f);
  return frame;
}

cv::Mat FrameRenderer::render(const std::vector<RenderScene>& exposure, long frame_index, double t_s) const {
  cv::Mat exact = render_exact(exposure);
  const double gain = 1.0 + options_.flicker_amplitude * std::sin(2.0 * M_PI * options_.flicker_hz * t_s);
  SplitMix64 rng{options_.seed * 0xD1B54A32D192ED03ull ^ (static_cast<uint64_t>(frame_index) + 1) * 0x9E3779B97F4A7C15ull};
  const bool noisy = options_.read_noise > 0.0 || options_.shot_noise > 0.0;
  const double full = options_.bit_depth == 8 ? 255.0 : 65535.0;
  cv::Mat out(options_.size, options_.bit_depth == 8 ? CV_8U : CV_16U);
  double spare = 0.0;
  bool has_spare = false;
  auto normal = [&] {
    if (has_spare) {
      has_spare = false;
      return spare;
    }
    const double r = std::sqrt(-2.0 * std::log(rng.uniform())), a = 2.0 * M_PI * rng.uniform();
    spare = r * std::sin(a);
    has_spare = true;
    return r * std::cos(a);
  };
  for (int y = 0; y < out.rows; ++y) {
    const double* in = exact.ptr<double>(y);
    for (int x = 0; x < out.cols; ++x) {
      double v = in[x] * gain;
      if (noisy) {
        const double sigma = std::sqrt(options_.read_noise * options_.read_noise +
                                       options_.shot_noise * options_.shot_noise * std::max(v, 0.0));
        v += sigma * normal();
      }
      const double q = std::clamp(std::round(v * full), 0.0, full);
      if (options_.bit_depth == 8)
        out.at<uint8_t>(y, x) = static_cast<uint8_t>(q);
      else
        out.at<uint16_t>(y, x) = static_cast<uint16_t>(q);
    }
  }
  return out;
}

}  // namespace flexid::tracker
