// A small supersampled renderer for the tracker's tests: a disk-and-ring target (or a dark dot, a
// square distractor, a textured patch) on a background with uneven illumination, motion blur, sensor
// noise, brightness flicker and 8/16-bit quantisation. Its truth is analytic, not the tracker's.
#pragma once

#include <cmath>
#include <cstdlib>
#include <functional>
#include <vector>

#include <opencv2/core.hpp>

namespace flexid::tracker::test {

/// Fewer frames under the sanitizers (CI sets FLEXID_SANITIZED=1).
inline int frames(int normal, int sanitized) { return std::getenv("FLEXID_SANITIZED") ? sanitized : normal; }

struct DiskRing {
  double r1 = 6.0, r2 = 10.0;                         // disk edge, ring outer edge [px]
  double disk = 220.0, ring = 40.0, background = 120.0;  // reflectances (grey levels at gain 1)
};

struct Illumination {
  double gain = 1.0;       // flicker: multiplies everything
  double gradient = 0.0;   // relative change per pixel along u (uneven light): 1 + gradient (u - u_mid)
  double vignette = 0.0;   // relative fall-off at the corners
};

/// Reflectance image: background everywhere, then each painter adds its shape supersampled.
class Scene {
 public:
  Scene(int w, int h, double background) : img_(h, w, background), bg_(background) {}

  /// Paints f(dx, dy) (reflectance, or NaN for "leave as is") over the box of radius `reach` around c,
  /// averaging ss x ss samples per pixel.
  void paint(cv::Point2d c, double reach, int ss, const std::function<double(double, double)>& f) {
    const int x0 = std::max(0, static_cast<int>(std::floor(c.x - reach))), x1 = std::min(img_.cols - 1, static_cast<int>(std::ceil(c.x + reach)));
    const int y0 = std::max(0, static_cast<int>(std::floor(c.y - reach))), y1 = std::min(img_.rows - 1, static_cast<int>(std::ceil(c.y + reach)));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        double acc = 0;
        for (int sy = 0; sy < ss; ++sy)
          for (int sx = 0; sx < ss; ++sx) {
            const double px = x - 0.5 + (sx + 0.5) / ss, py = y - 0.5 + (sy + 0.5) / ss;
            const double v = f(px - c.x, py - c.y);
            acc += std::isnan(v) ? img_(y, x) : v;
          }
        img_(y, x) = static_cast<float>(acc / (ss * ss));
      }
  }
  void disk_ring(cv::Point2d c, const DiskRing& t, int ss = 8) {
    paint(c, t.r2 + 1.0, ss, [&](double dx, double dy) {
      const double d = std::hypot(dx, dy);
      return d < t.r1 ? t.disk : (d < t.r2 ? t.ring : std::nan(""));
    });
  }
  void dot(cv::Point2d c, double r, double level, int ss = 8) {
    paint(c, r + 1.0, ss, [&](double dx, double dy) { return std::hypot(dx, dy) < r ? level : std::nan(""); });
  }
  void square(cv::Point2d c, double half, double level) {
    paint(c, half + 1.0, 4, [&](double dx, double dy) {
      return (std::abs(dx) < half && std::abs(dy) < half) ? level : std::nan("");
    });
  }
  cv::Mat1f& image() { return img_; }
  double background() const { return bg_; }

 private:
  cv::Mat1f img_;
  double bg_;
};

/// Reflectance * illumination, plus noise, quantised to `type` (CV_8U or CV_16U, 16 bit scaled by 256).
inline cv::Mat expose(const cv::Mat1f& reflectance, const Illumination& light, double noise_sigma, cv::RNG& rng, int type = CV_8U) {
  cv::Mat1f f = reflectance.clone();
  const double um = 0.5 * (f.cols - 1), vm = 0.5 * (f.rows - 1), rr = um * um + vm * vm;
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x) {
      const double g = light.gain * (1.0 + light.gradient * (x - um)) *
                       (1.0 - light.vignette * ((x - um) * (x - um) + (y - vm) * (y - vm)) / rr);
      f(y, x) = static_cast<float>(f(y, x) * g);
    }
  const double scale = type == CV_16U ? 256.0 : 1.0;
  if (noise_sigma > 0) {
    cv::Mat1f n(f.size());
    rng.fill(n, cv::RNG::NORMAL, 0.0, noise_sigma);
    f += n;
  }
  cv::Mat out;
  f.convertTo(out, type, scale);  // rounds and saturates
  return out;
}

/// A damped elliptical path: the truth of the accuracy tests [px].
struct DampedPath {
  cv::Point2d centre{64.0, 48.0};
  double amplitude_u = 30.0, amplitude_v = 12.0, period_frames = 50.0, decay_frames = 2000.0;
  cv::Point2d at(double frame) const {
    const double e = std::exp(-frame / decay_frames), w = 2.0 * M_PI / period_frames;
    return {centre.x + amplitude_u * e * std::cos(w * frame), centre.y + amplitude_v * e * std::sin(w * frame + 0.3)};
  }
};

}  // namespace flexid::tracker::test
