#include "camera_observation.h"

#include <algorithm>
#include <stdexcept>

#include <opencv2/calib3d.hpp>

namespace flexid::app {

namespace {

class CameraObservation : public identify::Observation {
 public:
  CameraObservation(const tracker::PerspectiveCamera& camera, const Eigen::Vector3d& reference)
      : camera_(camera),
        metres_per_px_(1.0 / camera.pixels_per_metre(cv::Point3d(reference.x(), reference.y(), reference.z()))) {}
  std::string name() const override { return "camera"; }
  int dimensions() const override { return 2; }
  void check(const identify::MeasuredPath& t) const override {
    if (t.u_px.size() != t.size() || t.v_px.size() != t.size())
      throw std::invalid_argument("fit: a camera fit needs u_px and v_px for every sample of the track");
  }
  Eigen::Vector3d measured(const identify::MeasuredPath& t, size_t k) const override {
    return {t.u_px[k], t.v_px[k], 0.0};
  }
  Eigen::Vector3d predict(const Eigen::Vector3d& p, Eigen::Matrix3d* J) const override {
    cv::Matx23d d;
    const cv::Point2d uv = camera_.project(cv::Point3d(p.x(), p.y(), p.z()), J ? &d : nullptr);
    if (J) {
      J->setZero();
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 3; ++j) (*J)(i, j) = d(i, j);
    }
    return {uv.x, uv.y, 0.0};
  }
  double metres_per_unit() const override { return metres_per_px_; }
  std::vector<identify::InputTolerance> inputs(const identify::SpecTolerances& t) const override {
    const bool distorted = std::any_of(camera_.dist_coeffs.begin(), camera_.dist_coeffs.end(),
                                       [](double k) { return k != 0.0; });
    return identify::camera_input_tolerances(t, distorted);
  }
  Eigen::Vector3d predict_moved(const Eigen::Vector3d& p, const std::string& name, double delta) const override {
    const cv::Point2d uv = moved(name, delta).project(cv::Point3d(p.x(), p.y(), p.z()));
    return {uv.x, uv.y, 0.0};
  }

 private:
  static int axis(char c) { return c >= 'x' && c <= 'z' ? c - 'x' : -1; }
  // The camera with one input moved (camera_input_tolerances' names and units).
  tracker::PerspectiveCamera moved(const std::string& name, double delta) const {
    tracker::PerspectiveCamera c = camera_;
    if (name == "focal_length") {
      for (int j = 0; j < 2; ++j) c.camera_matrix(0, j) *= 1.0 + delta;  // fx and the skew
      c.camera_matrix(1, 1) *= 1.0 + delta;
    } else if (name == "principal_point_u_px" || name == "principal_point_v_px") {
      c.camera_matrix(name == "principal_point_u_px" ? 0 : 1, 2) += delta;
    } else if (name == "distortion") {
      for (double& k : c.dist_coeffs) k *= 1.0 + delta;
    } else if (name.rfind("camera_position_", 0) == 0 && name.size() == 19 && axis(name[16]) >= 0) {
      // The centre C = -R^T t moves by delta along world axis a: t' = t - R delta e_a.
      const int a = axis(name[16]);
      c.translation_m -= delta * cv::Vec3d(c.rotation(0, a), c.rotation(1, a), c.rotation(2, a));
    } else if (name.rfind("camera_angle_", 0) == 0 && name.size() == 18 && axis(name[13]) >= 0) {
      // A rotation about the camera's own axis a, its centre fixed: X_c' = Q X_c, so R' = Q R, t' = Q t.
      cv::Vec3d w(0, 0, 0);
      w[axis(name[13])] = delta;
      cv::Matx33d Q;
      cv::Rodrigues(w, Q);
      c.rotation = Q * c.rotation;
      c.translation_m = Q * c.translation_m;
    } else {
      throw std::invalid_argument("the camera observation has no input '" + name + "'");
    }
    return c;
  }

  tracker::PerspectiveCamera camera_;
  double metres_per_px_;
};

}  // namespace

std::unique_ptr<identify::Observation> camera_observation(const tracker::PerspectiveCamera& camera,
                                                          const Eigen::Vector3d& reference_m) {
  return std::make_unique<CameraObservation>(camera, reference_m);
}

}  // namespace flexid::app
