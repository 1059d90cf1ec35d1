#include "camera_observation.h"

#include <stdexcept>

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

 private:
  tracker::PerspectiveCamera camera_;
  double metres_per_px_;
};

}  // namespace

std::unique_ptr<identify::Observation> camera_observation(const tracker::PerspectiveCamera& camera,
                                                          const Eigen::Vector3d& reference_m) {
  return std::make_unique<CameraObservation>(camera, reference_m);
}

}  // namespace flexid::app
