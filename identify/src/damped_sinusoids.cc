#include "flexid/identify/damped_sinusoids.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

#include <Eigen/Dense>
#include <ceres/ceres.h>
#include <ceres/tiny_solver.h>

#include "damped_sinusoids_start.h"
#include "flexid/identify/robust_covariance.h"

namespace flexid::identify {

namespace {

using cd = std::complex<double>;
using sinusoid_detail::Blocks;
using sinusoid_detail::DecayStart;
using sinusoid_detail::DecayWindows;
using sinusoid_detail::LinearFit;

/// The block-averaged model and its Jacobian. Parameters: c0, c1, then per mode omega, sigma, a, b.
class Model {
 public:
  Model(const Blocks& b, int modes) : b_(b), K_(modes), P_(2 + 4 * modes) {}
  int num_params() const { return P_; }
  int num_residuals() const { return static_cast<int>(b_.tau.size()); }

  /// r_i = sqrt(m_i) (model_i - mean_i) for blocks [lo, hi); J row-major ((hi - lo) x P) when not null.
  void evaluate(const double* p, size_t lo, size_t hi, double* r, double* J) const {
    prepare(p);
    const int P = P_;
    for (size_t i = lo; i < hi; ++i) {
      const double w = b_.sqrtm[i];
      r[i - lo] = w * (p[0] + p[1] * b_.tau[i] - b_.mean[i]);
      if (J) {
        double* row = J + (i - lo) * static_cast<size_t>(P);
        row[0] = w;
        row[1] = w * b_.tau[i];
      }
    }
    const size_t nm = static_cast<size_t>(b_.M) + 1;
    for (int k = 0; k < K_; ++k) {
      const cd s(-p[3 + 4 * k], p[2 + 4 * k]), C(p[4 + 4 * k], -p[5 + 4 * k]);
      const cd* H = &H_[static_cast<size_t>(k) * nm];
      const cd* Hp = &Hp_[static_cast<size_t>(k) * nm];
      const cd* stepm = &step_[static_cast<size_t>(k) * nm];
      cd z(1, 0);
      for (size_t i = lo; i < hi; ++i) {
        const double tau = b_.tau[i];
        const size_t m = static_cast<size_t>(b_.m[i]);
        z = (b_.cont[i] && i > lo) ? z * stepm[m] : std::exp(s * tau);
        const cd E = H[m] * z;
        const double w = b_.sqrtm[i];
        r[i - lo] += w * (C * E).real();
        if (J) {
          double* row = J + (i - lo) * static_cast<size_t>(P) + 2 + 4 * k;
          const cd D = C * (Hp[m] + tau * H[m]) * z;
          row[0] = -w * D.imag();
          row[1] = -w * D.real();
          row[2] = w * E.real();
          row[3] = w * E.imag();
        }
      }
    }
  }

 private:
  /// H_m(s) = mean over j of e^{s (j - (m-1)/2) h} and its s-derivative for m = 1..M, per mode;
  /// recomputed only when the parameters change (Ceres evaluates the chunks with the same ones).
  void prepare(const double* p) const {
    if (!last_.empty() && std::equal(last_.begin(), last_.end(), p)) return;
    last_.assign(p, p + P_);
    const size_t nm = static_cast<size_t>(b_.M) + 1;
    H_.assign(static_cast<size_t>(K_) * nm, cd(0, 0));
    Hp_.assign(static_cast<size_t>(K_) * nm, cd(0, 0));
    step_.assign(static_cast<size_t>(K_) * nm, cd(0, 0));
    for (int k = 0; k < K_; ++k) {
      const cd s(-p[3 + 4 * k], p[2 + 4 * k]);
      for (int m = 1; m <= b_.M; ++m) {
        cd h(0, 0), hp(0, 0);
        for (int j = 0; j < m; ++j) {
          const double d = (j - 0.5 * (m - 1)) * b_.step;
          const cd e = std::exp(s * d);
          h += e;
          hp += d * e;
        }
        H_[static_cast<size_t>(k) * nm + static_cast<size_t>(m)] = h / static_cast<double>(m);
        Hp_[static_cast<size_t>(k) * nm + static_cast<size_t>(m)] = hp / static_cast<double>(m);
        step_[static_cast<size_t>(k) * nm + static_cast<size_t>(m)] = std::exp(s * (m * b_.step));
      }
    }
  }

  const Blocks& b_;
  int K_, P_;
  mutable std::vector<double> last_;
  mutable std::vector<cd> H_, Hp_, step_;
};

/// One chunk of blocks as a Ceres residual block (small chunks keep Ceres' scratch small).
class ModelCost : public ceres::CostFunction {
 public:
  ModelCost(const Model& m, size_t lo, size_t hi) : m_(m), lo_(lo), hi_(hi) {
    set_num_residuals(static_cast<int>(hi - lo));
    mutable_parameter_block_sizes()->push_back(m.num_params());
  }
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    m_.evaluate(p[0], lo_, hi_, r, J ? J[0] : nullptr);
    for (int i = 0; i < num_residuals(); ++i)
      if (!std::isfinite(r[i])) return false;
    return true;
  }

 private:
  const Model& m_;
  size_t lo_, hi_;
};

/// The model as a TinySolver function: the column-major n x P Jacobian filled from row-major chunks.
class TinyModel {
 public:
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = Eigen::Dynamic };
  explicit TinyModel(const Model& m) : m_(m), chunk_(256 * static_cast<size_t>(m.num_params())) {}
  int NumResiduals() const { return m_.num_residuals(); }
  int NumParameters() const { return m_.num_params(); }
  bool operator()(const double* p, double* r, double* J) const {
    const size_t n = static_cast<size_t>(m_.num_residuals()), P = static_cast<size_t>(m_.num_params());
    for (size_t lo = 0; lo < n; lo += 256) {
      const size_t hi = std::min(n, lo + 256);
      m_.evaluate(p, lo, hi, r + lo, J ? chunk_.data() : nullptr);
      if (J)
        for (size_t i = lo; i < hi; ++i)
          for (size_t c = 0; c < P; ++c) J[c * n + i] = chunk_[(i - lo) * P + c];
    }
    for (size_t i = 0; i < n; ++i)
      if (!std::isfinite(r[i])) return false;
    return true;
  }

 private:
  const Model& m_;
  mutable std::vector<double> chunk_;
};

}  // namespace

struct DampedSinusoidWorkspace::Impl {
  ceres::TinySolver<TinyModel> tiny;
};
DampedSinusoidWorkspace::DampedSinusoidWorkspace() : impl_(std::make_unique<Impl>()) {}
DampedSinusoidWorkspace::~DampedSinusoidWorkspace() = default;

double DampedSinusoidFit::evaluate(double t, int only) const {
  const double tau = t - t_ref_s;
  double y = only < 0 ? offset + slope_per_s * tau : 0.0;
  for (size_t k = 0; k < modes.size(); ++k) {
    if (only >= 0 && static_cast<size_t>(only) != k) continue;
    const FittedMode& m = modes[k];
    const double om = 2 * M_PI * m.f_damped_hz;
    y += std::exp(-m.sigma_per_s * tau) * (m.a * std::cos(om * tau) + m.b * std::sin(om * tau));
  }
  return y;
}

void DampedSinusoidFit::mode_values(const Signal& s, double step_s, int k, std::vector<double>* out) const {
  const FittedMode& m = modes.at(static_cast<size_t>(k));
  const cd sp(-m.sigma_per_s, 2 * M_PI * m.f_damped_hz), C(m.a, -m.b), step = std::exp(sp * step_s);
  out->resize(s.value.size());
  cd z;
  for (size_t i = 0; i < s.value.size(); ++i) {
    // Rotate from the previous frame; re-anchor after a gap and every 1024 frames (round-off).
    if (i > 0 && s.frame[i] == s.frame[i - 1] + 1 && (i & 1023) != 0)
      z *= step;
    else
      z = std::exp(sp * (s.t_s[i] - t_ref_s));
    (*out)[i] = (C * z).real();
  }
}

namespace {

/// The parameter vector: the line and each mode's amplitudes linear in its start omega and sigma.
std::vector<double> initial_parameters(const Blocks& b, const std::vector<double>& om, const std::vector<double>& sg) {
  const int K = static_cast<int>(om.size()), P = 2 + 4 * K;
  const LinearFit lin = sinusoid_detail::linear_amplitudes(b, 0, b.tau.size(), om, sg);
  std::vector<double> p(static_cast<size_t>(P));
  p[0] = lin.x[0];
  p[1] = lin.x[1];
  for (int k = 0; k < K; ++k) {
    p[static_cast<size_t>(2 + 4 * k)] = om[static_cast<size_t>(k)];
    p[static_cast<size_t>(3 + 4 * k)] = sg[static_cast<size_t>(k)];
    p[static_cast<size_t>(4 + 4 * k)] = lin.x[2 + 2 * k];
    p[static_cast<size_t>(5 + 4 * k)] = lin.x[3 + 2 * k];
  }
  return p;
}

struct Solution {
  int iterations = 0;
  bool converged = false;
};

/// Levenberg–Marquardt by TinySolver from *p, in place (its storage in the workspace when given).
Solution solve_tiny(const Model& model, int max_iterations, DampedSinusoidWorkspace* workspace, std::vector<double>* p) {
  const int P = model.num_params();
  Solution out;
  DampedSinusoidWorkspace local;
  DampedSinusoidWorkspace& ws = workspace ? *workspace : local;
  ceres::TinySolver<TinyModel>& solver = ws.impl().tiny;
  const TinyModel fn(model);
  std::vector<double> r0(static_cast<size_t>(model.num_residuals()));
  fn(p->data(), r0.data(), nullptr);
  double cost0 = 0;
  for (double v : r0) cost0 += 0.5 * v * v;
  solver.options.max_num_iterations = max_iterations;
  solver.options.function_tolerance = 1e-14 * cost0;  // absolute in TinySolver: relative to the start
  solver.options.parameter_tolerance = 1e-12;
  solver.options.gradient_tolerance = 0.0;
  solver.options.cost_threshold = 0.0;  // a clean trace is fitted to round-off
  Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(p->data(), P);
  const auto& sum = solver.Solve(fn, &x);
  for (int i = 0; i < P; ++i) (*p)[static_cast<size_t>(i)] = x[i];
  out.iterations = sum.iterations;
  out.converged = sum.status != ceres::TinySolver<TinyModel>::HIT_MAX_ITERATIONS && std::isfinite(sum.final_cost);
  return out;
}

/// Levenberg–Marquardt by a ceres::Problem of chunked residual blocks from *p, in place.
Solution solve_ceres(const Model& model, int max_iterations, std::vector<double>* p) {
  const size_t n = static_cast<size_t>(model.num_residuals());
  Solution out;
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  constexpr size_t kChunk = 512;
  for (size_t lo = 0; lo < n; lo += kChunk)
    problem.AddResidualBlock(new ModelCost(model, lo, std::min(n, lo + kChunk)), nullptr, p->data());
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = 1e-14;
  so.parameter_tolerance = 1e-12;
  so.gradient_tolerance = 1e-16;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  out.iterations = static_cast<int>(summary.iterations.size());
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  return out;
}

/// The covariance s^2 (J^T J)^-1 at the solution p; *s2_out = s^2, the residual variance.
Eigen::MatrixXd covariance(const Model& model, const std::vector<double>& p, double* s2_out);

/// The Newey-West covariance at p (robust_covariance.h): the block residuals in time order, each
/// block one sample of the scores, the bandwidth chosen from the data.
RobustCovariance robust_covariance(const Model& model, const std::vector<double>& p) {
  const int P = model.num_params();
  const size_t n = static_cast<size_t>(model.num_residuals());
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J(static_cast<Eigen::Index>(n), P);
  Eigen::VectorXd r(static_cast<Eigen::Index>(n));
  model.evaluate(p.data(), 0, n, r.data(), J.data());
  // Columns scaled to unit norm (they differ by orders of magnitude), the covariance scaled back.
  const Eigen::VectorXd d = J.colwise().norm().transpose().cwiseMax(1e-300).cwiseInverse();
  RobustCovariance c = newey_west_covariance(J * d.asDiagonal(), r, 1, -1, Prewhitening::kResidualAr1);
  c.covariance = (d.asDiagonal() * c.covariance * d.asDiagonal()).eval();
  return c;
}

Eigen::MatrixXd covariance(const Model& model, const std::vector<double>& p, double* s2_out) {
  const int P = model.num_params();
  const size_t n = static_cast<size_t>(model.num_residuals());
  // J^T J and r^T r accumulated chunk by chunk (no n x P matrix).
  constexpr size_t kCov = 256;
  std::vector<double> r(kCov), Jv(kCov * static_cast<size_t>(P));
  Eigen::MatrixXd JtJ = Eigen::MatrixXd::Zero(P, P);
  double rtr = 0;
  for (size_t lo = 0; lo < n; lo += kCov) {
    const size_t hi = std::min(n, lo + kCov);
    model.evaluate(p.data(), lo, hi, r.data(), Jv.data());
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(
        Jv.data(), static_cast<Eigen::Index>(hi - lo), P);
    JtJ.noalias() += J.transpose() * J;
    for (size_t i = 0; i < hi - lo; ++i) rtr += r[i] * r[i];
  }
  const double dof = static_cast<double>(n) - P;
  const double s2 = rtr / dof;
  // Scale to unit diagonal before inverting (columns differ by orders of magnitude).
  const Eigen::VectorXd d = JtJ.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd Sn = d.asDiagonal() * JtJ * d.asDiagonal();
  Eigen::MatrixXd cov = s2 * (d.asDiagonal() * Sn.ldlt().solve(Eigen::MatrixXd::Identity(P, P)) * d.asDiagonal());
  *s2_out = s2;
  return cov;
}

/// Mode k of the solution p as a FittedMode: frequencies, damping, amplitude at t_first, standard errors.
FittedMode fitted_mode(const std::vector<double>& p, const Eigen::MatrixXd& cov, int k, double t_first) {
  const int io = 2 + 4 * k, is = io + 1, ia = io + 2, ib = io + 3;
  const double w = p[static_cast<size_t>(io)], sgk = p[static_cast<size_t>(is)];
  const double a = p[static_cast<size_t>(ia)], bb = p[static_cast<size_t>(ib)];
  FittedMode m;
  m.a = a;
  m.b = bb;
  m.sigma_per_s = sgk;
  m.f_damped_hz = w / (2 * M_PI);
  const double wn = std::hypot(w, sgk);
  m.omega_rad_s = wn;
  m.f_hz = wn / (2 * M_PI);
  m.zeta = sgk / wn;
  m.log_decrement = 2 * M_PI * sgk / w;
  // Gradients with respect to (omega, sigma).
  const Eigen::Matrix2d C2 = (Eigen::Matrix2d() << cov(io, io), cov(io, is), cov(is, io), cov(is, is)).finished();
  auto sd = [&](double gw, double gs) {
    const Eigen::Vector2d g(gw, gs);
    return std::sqrt(std::max(0.0, g.dot(C2 * g)));
  };
  m.omega_std_rad_s = sd(w / wn, sgk / wn);
  m.f_std_hz = m.omega_std_rad_s / (2 * M_PI);
  m.zeta_std = sd(-sgk * w / (wn * wn * wn), w * w / (wn * wn * wn));
  m.log_decrement_std = sd(-2 * M_PI * sgk / (w * w), 2 * M_PI / w);
  m.sigma_std_per_s = std::sqrt(std::max(0.0, cov(is, is)));
  const double A0 = std::hypot(a, bb), g = std::exp(-sgk * t_first);
  m.amplitude = A0 * g;
  // d(A0 g)/d(a, b, sigma)
  Eigen::Vector3d ga(A0 > 0 ? a / A0 * g : 0, A0 > 0 ? bb / A0 * g : 0, -t_first * A0 * g);
  Eigen::Matrix3d C3;
  const int id[3] = {ia, ib, is};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) C3(i, j) = cov(id[i], id[j]);
  m.amplitude_std = std::sqrt(std::max(0.0, ga.dot(C3 * ga)));
  return m;
}

}  // namespace

DampedSinusoidFit fit_damped_sinusoids(const Signal& s, const SignalLayout& L,
                                       const std::vector<DampedSinusoidStart>& start,
                                       const DampedSinusoidOptions& o, DampedSinusoidWorkspace* workspace) {
  if (start.empty()) throw std::invalid_argument("damped sinusoid fit: no starting frequency");
  const int K = static_cast<int>(start.size());
  double fmax = 0;
  for (const auto& st : start) {
    if (!(st.f_hz > 0)) throw std::invalid_argument("damped sinusoid fit: starting frequencies must be positive");
    fmax = std::max(fmax, st.f_hz);
  }
  const double dt = L.step_s;
  const int M = std::max(1, static_cast<int>(std::floor(1.0 / (fmax * dt * o.blocks_per_period))));
  // The reference time: the first sample (where a decaying mode's amplitude is best defined).
  const double f_ref = static_cast<double>(s.frame.front());
  const Blocks fine = sinusoid_detail::make_blocks(s, L, f_ref, M, [M](double) { return M; });
  const int P = 2 + 4 * K;
  if (static_cast<int>(fine.tau.size()) < 2 * P)
    throw std::invalid_argument("damped sinusoid fit: too few samples for " + std::to_string(K) + " modes");

  // Start: sigma from the decay of the amplitudes in up to 8 consecutive windows (each a linear fit
  // with sigma = 0; windows where a mode is below 3 standard errors are left out), then the linear
  // parameters for those sigmas.
  std::vector<double> om(static_cast<size_t>(K));
  for (int k = 0; k < K; ++k) om[static_cast<size_t>(k)] = 2 * M_PI * start[static_cast<size_t>(k)].f_hz;
  const DecayWindows windows = sinusoid_detail::decay_windows(fine, om, P);
  const DecayStart decay = sinusoid_detail::decay_rates(start, om, windows);
  Blocks adapted;
  const bool adaptive =
      sinusoid_detail::adaptive_blocks(s, L, start, o, fine, f_ref, fmax, decay, windows.min_var, &adapted);
  const Blocks& b = adaptive ? adapted : fine;
  std::vector<double> p = initial_parameters(b, om, decay.sigma);

  const Model model(b, K);
  const Solution sol = o.solver == DampedSinusoidOptions::Solver::kTinySolver
                           ? solve_tiny(model, o.max_iterations, workspace, &p)
                           : solve_ceres(model, o.max_iterations, &p);
  double s2 = 0;
  const Eigen::MatrixXd cov = covariance(model, p, &s2);
  const size_t n = b.tau.size();

  DampedSinusoidFit f;
  f.t_ref_s = s.t_s.front() + (f_ref - static_cast<double>(s.frame.front())) * dt;
  f.offset = p[0];
  f.slope_per_s = p[1];
  f.noise_std = std::sqrt(s2);
  f.block_length = M;
  f.blocks = static_cast<int>(n);
  f.iterations = sol.iterations;
  f.converged = sol.converged;
  const double t_first = s.t_s.front() - f.t_ref_s;
  RobustCovariance robust;
  try {
    robust = robust_covariance(model, p);
  } catch (const std::invalid_argument&) {
    robust.covariance = cov;  // a rank-deficient J: the white-noise covariance stands in
  }
  f.robust_bandwidth = robust.bandwidth;
  for (int k = 0; k < K; ++k) {
    FittedMode m = fitted_mode(p, cov, k, t_first);
    const FittedMode mr = fitted_mode(p, robust.covariance, k, t_first);
    m.f_std_robust_hz = mr.f_std_hz;
    m.zeta_std_robust = mr.zeta_std;
    m.log_decrement_std_robust = mr.log_decrement_std;
    m.sigma_std_robust_per_s = mr.sigma_std_per_s;
    m.start_index = k;
    f.modes.push_back(m);
  }
  std::sort(f.modes.begin(), f.modes.end(), [](const FittedMode& x, const FittedMode& y) { return x.f_hz < y.f_hz; });
  return f;
}

}  // namespace flexid::identify
