// The renderer against geometry: a disk's intensity centroid and area, a line's integrated darkness,
// motion blur as the mean of the exposure's instants, lens distortion against OpenCV's projectPoints,
// the noise's standard deviation, flicker, and byte-identical reruns; the footage writer round trip.
#include "flexid/tracker/render.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "flexid/tracker/video_writer.h"

namespace flexid::tracker {
namespace {

RenderOptions flat_options(cv::Size size = {96, 80}) {
  RenderOptions o;
  o.size = size;
  o.background_level = 0.5;
  o.background_gradient = o.background_gradient_v = o.vignette = 0.0;
  o.read_noise = 0.0;
  return o;
}

// Centroid and total of |I - B| (B the flat background).
void moments(const cv::Mat& img, double B, double* cu, double* cv_, double* total) {
  double s = 0, su = 0, sv = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const double w = std::abs(img.at<double>(y, x) - B);
      s += w;
      su += w * x;
      sv += w * y;
    }
  *cu = su / s;
  *cv_ = sv / s;
  *total = s;
}

RenderScene disk_scene(cv::Point2d c, double r) {
  RenderScene s;
  RenderTarget t;
  t.centre_px = c;
  t.inner_radius_px = t.outer_radius_px = r;  // a plain light disk
  t.disk_intensity = 0.9;
  s.targets.push_back(t);
  return s;
}

// The centroid of a rendered disk is its analytic centre. Tolerance 0.01 px: what a tracker's
// sub-pixel estimate is asked for; the signed-distance coverage at 4x4 samples lands within ~1e-3.
TEST(Renderer, DiskCentroidAndAreaMatchGeometry) {
  const FrameRenderer r(flat_options());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> off(-0.5, 0.5);
  double worst = 0.0;
  for (int k = 0; k < 12; ++k) {
    const cv::Point2d c(40.0 + off(rng), 37.0 + off(rng));
    const double radius = 4.0 + 0.5 * k;
    const cv::Mat img = r.render_exact({disk_scene(c, radius)});
    double u, v, total;
    moments(img, 0.5, &u, &v, &total);
    worst = std::max({worst, std::abs(u - c.x), std::abs(v - c.y)});
    // Area: total contrast / (0.9 - 0.5) against pi r^2; 0.3 %: the coverage's error on a curved edge.
    EXPECT_NEAR(total / 0.4, M_PI * radius * radius, 3e-3 * M_PI * radius * radius) << "radius " << radius;
  }
  EXPECT_LT(worst, 0.01);
  std::cout << "worst disk centroid error " << worst << " px\n";
}

// A horizontal line of width w and length L with round caps covers L w + pi w^2 / 4 pixels.
TEST(Renderer, PolylineCoversItsWidthAndJointsDoNotDoubleDarken) {
  const FrameRenderer r(flat_options());
  for (double w : {0.8, 1.0, 2.5}) {
    RenderScene s;
    RenderPolyline line;
    line.width_px = w;
    line.intensity = 0.1;
    // Three collinear segments: the joints must not darken twice.
    line.points_px = {{10.3, 40.2}, {30.0, 40.2}, {50.7, 40.2}, {70.3, 40.2}};
    s.polylines.push_back(line);
    const cv::Mat img = r.render_exact({s});
    double u, v, total;
    moments(img, 0.5, &u, &v, &total);
    const double expected = 60.0 * w + M_PI * w * w / 4.0;
    EXPECT_NEAR(total / 0.4, expected, 0.01 * expected) << "width " << w;  // 1 %: sampling of the caps
    // Along the line the centroid is exact; across a line thinner than a pixel the pixel grid's
    // centroid is not the line's (box filtering then sampling), so only 0.1 px is asked there.
    EXPECT_NEAR(u, 40.3, 0.01);
    EXPECT_NEAR(v, 40.2, 0.1);
  }
}

// Motion blur: the exposure's instants are averaged, so the blurred disk's centroid is their mean.
TEST(Renderer, MotionBlurAveragesTheExposure) {
  const FrameRenderer r(flat_options());
  std::vector<RenderScene> exposure;
  for (int m = 0; m < 7; ++m) exposure.push_back(disk_scene({30.0 + 2.0 * m, 40.0 + 0.25 * m}, 5.0));
  const cv::Mat img = r.render_exact(exposure);
  double u, v, total;
  moments(img, 0.5, &u, &v, &total);
  EXPECT_NEAR(u, 36.0, 0.01);
  EXPECT_NEAR(v, 40.75, 0.01);
  EXPECT_NEAR(total / 0.4, M_PI * 25.0, 0.003 * M_PI * 25.0);
  // A second call starts from a clean slate (the scratch buffers were cleared).
  const cv::Mat again = r.render_exact(exposure);
  EXPECT_EQ(cv::norm(img, again, cv::NORM_INF), 0.0);
  const cv::Mat empty = r.render_exact({RenderScene{}});
  EXPECT_NEAR(cv::norm(empty - 0.5, cv::NORM_INF), 0.0, 1e-6);
}

// OpenCV's own projectPoints is the reference for the lens model.
TEST(Renderer, DistortionIsOpenCvsRadialModel) {
  RenderOptions o = flat_options({320, 240});
  o.k1 = -0.12;
  o.k2 = 0.03;
  const FrameRenderer r(o);
  const cv::Matx33d K = r.camera_matrix();
  const std::vector<double> dist = {o.k1, o.k2, 0.0, 0.0, 0.0};
  for (const cv::Point2d p : {cv::Point2d(10, 10), cv::Point2d(300, 25), cv::Point2d(159.5, 119.5),
                              cv::Point2d(250.25, 200.75)}) {
    // The undistorted pixel p is the ray ((p - c) / f, 1).
    const std::vector<cv::Point3d> ray = {{(p.x - K(0, 2)) / K(0, 0), (p.y - K(1, 2)) / K(1, 1), 1.0}};
    std::vector<cv::Point2d> img;
    cv::projectPoints(ray, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, dist, img);
    const cv::Point2d d = r.distort(p);
    EXPECT_NEAR(d.x, img[0].x, 1e-9);
    EXPECT_NEAR(d.y, img[0].y, 1e-9);
    const cv::Point2d back = r.undistort(d);
    EXPECT_NEAR(back.x, p.x, 1e-6);  // the fixed-point inverse converges far below a micro-pixel
    EXPECT_NEAR(back.y, p.y, 1e-6);
  }
  // A disk drawn at p appears, in the distorted frame, centred on distort(p) (to 0.02 px: the
  // lens also stretches the disk a little unevenly, which moves its centroid by ~ r^2 * d2(distort)).
  const cv::Point2d p(260.0, 190.0);
  const cv::Mat img = r.render_exact({disk_scene(p, 4.0)});
  double u, v, total;
  moments(img, 0.5, &u, &v, &total);
  EXPECT_NEAR(u, r.distort(p).x, 0.02);
  EXPECT_NEAR(v, r.distort(p).y, 0.02);
}

TEST(Renderer, NoiseHasItsSigmaAndIsSeeded) {
  RenderOptions o = flat_options({400, 300});
  o.read_noise = 0.02;
  const FrameRenderer r(o);
  const cv::Mat a = r.render({RenderScene{}}, 3, 0.0), b = r.render({RenderScene{}}, 3, 0.0);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);  // same seed and frame: same bytes
  const cv::Mat c = r.render({RenderScene{}}, 4, 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.0);  // another frame: other noise
  cv::Scalar mean, sd;
  cv::meanStdDev(a, mean, sd);
  // sigma 0.02 * 255 = 5.1 DN, plus rounding (1/12 DN^2); 120000 pixels estimate it to 0.2 %: 2 %.
  EXPECT_NEAR(sd[0], std::sqrt(5.1 * 5.1 + 1.0 / 12.0), 0.02 * 5.1);
  EXPECT_NEAR(mean[0], 127.5, 0.1);
  RenderOptions o2 = o;
  o2.seed = 2;
  EXPECT_GT(cv::norm(FrameRenderer(o2).render({RenderScene{}}, 3, 0.0), a, cv::NORM_L1), 0.0);
}

TEST(Renderer, FlickerScalesTheFrameAndSixteenBitsKeepTheDepth) {
  RenderOptions o = flat_options({64, 64});
  o.flicker_amplitude = 0.2;
  o.flicker_hz = 100.0;
  o.bit_depth = 16;
  const FrameRenderer r(o);
  const double t = 0.0025;  // a quarter period: gain 1.2
  const cv::Mat f = r.render({RenderScene{}}, 0, t);
  ASSERT_EQ(f.type(), CV_16UC1);
  EXPECT_NEAR(cv::mean(f)[0], std::round(0.5 * 1.2 * 65535.0), 0.5);
}

TEST(FootageWriter, PngFolderRoundTripsSixteenBitsWithItsFrameRate) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "flexid_render_test_png";
  std::filesystem::remove_all(dir);
  cv::Mat f(20, 30, CV_16U);
  cv::randu(f, 0, 65535);
  {
    FootageWriter w(dir.string() + "/", 250.0, f.size(), 16);
    w.write(f);
    w.write(f * 0.5);
    w.commit();
  }
  const cv::Mat back = cv::imread((dir / "frame_000000.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(cv::norm(back, f, cv::NORM_INF), 0.0);
  EXPECT_TRUE(std::filesystem::exists(dir / "frame_000001.png"));
  std::ifstream fps(dir / "fps");
  double value = 0;
  fps >> value;
  EXPECT_EQ(value, 250.0);
  // A folder holding anything else is not overwritten.
  std::ofstream(dir / "notes.txt") << "mine";
  EXPECT_THROW(FootageWriter(dir.string(), 250.0, f.size(), 16), std::invalid_argument);
  std::filesystem::remove_all(dir);
}

TEST(FootageWriter, AviIsReadBackByOpenCvAndBadPathsAreRefused) {
  const std::string file = (std::filesystem::temp_directory_path() / "flexid_render_test.avi").string();
  cv::Mat f(48, 64, CV_8U, cv::Scalar(100));
  cv::circle(f, {30, 20}, 8, cv::Scalar(230), -1);
  {
    FootageWriter w(file, 120.0, f.size(), 8);
    for (int k = 0; k < 5; ++k) w.write(f);
    w.commit();
  }
  cv::VideoCapture cap(file, cv::CAP_FFMPEG);
  ASSERT_TRUE(cap.isOpened());
  EXPECT_NEAR(cap.get(cv::CAP_PROP_FPS), 120.0, 1e-6);
  cv::Mat g;
  int n = 0;
  while (cap.read(g)) {
    cv::Mat grey;
    cv::cvtColor(g, grey, cv::COLOR_BGR2GRAY);
    EXPECT_LT(cv::norm(grey, f, cv::NORM_L1) / f.total(), 3.0);  // Motion JPEG: a few DN on average
    ++n;
  }
  EXPECT_EQ(n, 5);
  std::filesystem::remove(file);
  EXPECT_THROW(FootageWriter("x.webm", 100.0, f.size(), 8), std::invalid_argument);
  EXPECT_THROW(FootageWriter(file, 100.0, f.size(), 16), std::invalid_argument);
}

}  // namespace
}  // namespace flexid::tracker
