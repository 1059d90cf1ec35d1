// The structure-specific part of a fit's model: simulating the experiment (double or Jet) and
// sampling its marker path. Instantiated in fit_model_beam.cc and fit_model_plate.cc. Internal.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>

#include <ceres/jet.h>

#include "fit_model.h"
#include "flexid/ancf/simulate.h"

namespace flexid::identify::detail {

/// Cubic Hermite interpolation on the simulator's output steps: weights of p_i, v_i, p_i+1, v_i+1
/// and their time derivatives.
struct HermiteWeights {
  int i = 0;
  bool before = false;
  double w[4] = {1, 0, 0, 0};
  double dw[4] = {0, 0, 0, 0};
};
HermiteWeights hermite_at(const std::vector<double>& t, double time);

template <typename T, int D>
class MarkerPathSampler : public PathSampler {
 public:
  explicit MarkerPathSampler(ancf::MarkerPath<T, D> path) : path_(std::move(path)) {}

  PathSample at(double time) const override {
    PathSample s;
    const int np = 1 + ancf::derivative_count<T>();
    const HermiteWeights hw = hermite_at(path_.t_s, time);
    if (hw.before) {
      for (int c = 0; c < D; ++c)
        for (int k = 0; k < np; ++k) s.parts(c, k) = part(path_.position_m[0][c], k);
      return s;
    }
    const size_t i = static_cast<size_t>(hw.i);
    for (int c = 0; c < D; ++c) {
      const T* y[4] = {&path_.position_m[i][c], &path_.velocity_m_s[i][c], &path_.position_m[i + 1][c],
                       &path_.velocity_m_s[i + 1][c]};
      for (int k = 0; k < np; ++k) {
        double v = 0.0;
        for (int j = 0; j < 4; ++j) v += hw.w[j] * part(*y[j], k);
        s.parts(c, k) = v;
      }
      double dv = 0.0;
      for (int j = 0; j < 4; ++j) dv += hw.dw[j] * ancf::value_of(*y[j]);
      s.velocity_m_s[c] = dv;
    }
    return s;
  }

 private:
  // Part k of a coordinate, the derivative parts per unit internal unknown (the seed divided out).
  static double part(const T& x, int k) { return k == 0 ? ancf::value_of(x) : ancf::part_of(x, k) / kSeed; }
  ancf::MarkerPath<T, D> path_;
};

template <class Model>
class SimulatedFitModel : public FitModel {
 public:
  SimulatedFitModel(const ancf::Experiment<Model>& ex, const MeasuredPath& track, const FitOptions& options,
                    const Layout& layout, const Observation& observation, const Model* model)
      : FitModel(track, options, layout, observation, model->nominal_parameters(), ex.simulation.integrator.step_s),
        ex_(ex), model_(model) {
    // The fit's model takes the experiment's fixed steps, split only where Newton fails: error-controlled
    // splitting (the beam's default in simulate) chooses its substeps by the parameters, which would
    // make the objective piecewise in E and alpha (docs/ancf.md, "Steps Newton cannot take").
    ex_.simulation.integrator.local_error_tolerance = std::numeric_limits<double>::infinity();
  }

 protected:
  std::unique_ptr<PathSampler> simulate(const double* x, bool jet, double duration_s) override {
    if (!jet) return run<double>(x, duration_s);
    switch (layout().slots()) {
      case 2: return run<ceres::Jet<double, 2>>(x, duration_s);
      case 3: return run<ceres::Jet<double, 3>>(x, duration_s);
      case 4: return run<ceres::Jet<double, 4>>(x, duration_s);
      default: throw std::logic_error("fit: unexpected number of simulated unknowns");
    }
  }

 private:
  template <typename T>
  std::unique_ptr<PathSampler> run(const double* x, double duration_s) {
    ancf::Experiment<Model> ex = ex_;
    ex.simulation.duration_s = duration_s;
    ex.simulation.integrator.derivative_thread = !in_parallel_work();
    const ancf::Parameters<T> p = simulation_parameters<T>(layout(), x, nominal());
    return std::make_unique<MarkerPathSampler<T, Model::kDim>>(ancf::simulate_marker(*model_, ex, p));
  }

  ancf::Experiment<Model> ex_;
  const Model* model_;
};

/// The model and the fit model over it, kept together.
template <class Model>
class OwningFitModel : public SimulatedFitModel<Model> {
 public:
  OwningFitModel(std::unique_ptr<Model> model, const ancf::Experiment<Model>& ex, const MeasuredPath& track,
                 const FitOptions& options, const Layout& layout, const Observation& observation)
      : SimulatedFitModel<Model>(ex, track, options, layout, observation, model.get()), owned_(std::move(model)) {}

 private:
  std::unique_ptr<Model> owned_;
};

template <class Model>
std::unique_ptr<FitModel> make_fit_model(const ancf::Experiment<Model>& experiment, const MeasuredPath& track,
                                         const FitOptions& options, const Layout& layout,
                                         const Observation& observation) {
  auto model = std::make_unique<Model>(experiment.structure);
  return std::make_unique<OwningFitModel<Model>>(std::move(model), experiment, track, options, layout, observation);
}

}  // namespace flexid::identify::detail

#define FLEXID_IDENTIFY_INSTANTIATE_FIT_MODEL(Model)                                                              \
  template std::unique_ptr<FitModel> make_fit_model<Model>(const ancf::Experiment<Model>&, const MeasuredPath&, \
                                                           const FitOptions&, const Layout&, const Observation&);
