#include "flexid/identify/observation.h"

#include <cmath>
#include <stdexcept>

namespace flexid::identify {

std::vector<InputTolerance> Observation::inputs(const SpecTolerances&) const { return {}; }

Eigen::Vector3d Observation::predict_moved(const Eigen::Vector3d&, const std::string& name, double) const {
  throw std::invalid_argument("observation '" + this->name() + "' has no input '" + name + "'");
}

namespace {

class WorldObservation : public Observation {
 public:
  explicit WorldObservation(int dimensions) : d_(dimensions) {
    if (d_ != 2 && d_ != 3) throw std::invalid_argument("world observation: 2 or 3 dimensions");
  }
  std::string name() const override { return "world"; }
  int dimensions() const override { return d_; }
  void check(const MeasuredPath& t) const override {
    if (t.x_m.size() != t.size() || t.y_m.size() != t.size())
      throw std::invalid_argument("fit: the track's t_s, x_m and y_m differ in length");
    if (d_ == 3 && t.z_m.size() != t.size()) throw std::invalid_argument("fit: the track's t_s and z_m differ in length");
  }
  Eigen::Vector3d measured(const MeasuredPath& t, size_t k) const override {
    return {t.x_m[k], t.y_m[k], d_ == 3 ? t.z_m[k] : 0.0};
  }
  Eigen::Vector3d predict(const Eigen::Vector3d& p, Eigen::Matrix3d* J) const override {
    if (J) J->setIdentity();
    return p;
  }

 private:
  int d_;
};

}  // namespace

std::unique_ptr<Observation> world_observation(int dimensions) { return std::make_unique<WorldObservation>(dimensions); }

}  // namespace flexid::identify
