#include "flexid/identify/damped_sinusoids.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

#include <Eigen/Dense>
#include <ceres/ceres.h>

namespace flexid::identify {

namespace {

using cd = std::complex<double>;

/// Block averages of the samples: centre (in frames from the reference), mean value, count.
struct Blocks {
  std::vector<double> tau;    // [s] from t_ref
  std::vector<double> mean;   // block mean of the signal
  std::vector<double> sqrtm;  // sqrt(m): the weight of a mean of m samples
  std::vector<int> m;
  std::vector<char> cont;     // the block follows the previous one by exactly M frames (both full)
  int M = 1;
  double step = 0.0;
};

Blocks make_blocks(const Signal& s, const SignalLayout& L, int M, double f_ref) {
  Blocks b;
  b.M = M;
  b.step = L.step_s;
  size_t nb = 0;
  for (const Segment& g : L.segments) nb += (g.count + static_cast<size_t>(M) - 1) / static_cast<size_t>(M);
  b.tau.reserve(nb);
  b.mean.reserve(nb);
  b.sqrtm.reserve(nb);
  b.m.reserve(nb);
  b.cont.reserve(nb);
  double prev_centre = -1e300;
  int prev_m = 0;
  for (const Segment& g : L.segments) {
    for (size_t i = 0; i < g.count; i += static_cast<size_t>(M)) {
      const size_t k = std::min(static_cast<size_t>(M), g.count - i);
      double sum = 0;
      for (size_t j = 0; j < k; ++j) sum += s.value[g.first + i + j];
      const double centre = static_cast<double>(s.frame[g.first + i]) + 0.5 * static_cast<double>(k - 1);
      const int mi = static_cast<int>(k);
      b.tau.push_back((centre - f_ref) * L.step_s);
      b.mean.push_back(sum / static_cast<double>(k));
      b.sqrtm.push_back(std::sqrt(static_cast<double>(k)));
      b.m.push_back(mi);
      const bool c = mi == M && prev_m == M && centre - prev_centre == static_cast<double>(M) && (b.m.size() % 512) != 0;
      b.cont.push_back(c ? 1 : 0);
      prev_centre = centre;
      prev_m = mi;
    }
  }
  return b;
}

/// The block-averaged model and its Jacobian. Parameters: c0, c1, then per mode omega, sigma, a, b.
class Model {
 public:
  Model(const Blocks& b, int modes) : b_(b), K_(modes), P_(2 + 4 * modes) {}
  int num_params() const { return P_; }
  int num_residuals() const { return static_cast<int>(b_.tau.size()); }

  /// r_i = sqrt(m_i) (model_i - mean_i); J row-major (n x P) when not null.
  void evaluate(const double* p, double* r, double* J) const {
    const size_t n = b_.tau.size();
    const int P = P_;
    for (size_t i = 0; i < n; ++i) {
      const double w = b_.sqrtm[i];
      r[i] = w * (p[0] + p[1] * b_.tau[i] - b_.mean[i]);
      if (J) {
        double* row = J + i * static_cast<size_t>(P);
        row[0] = w;
        row[1] = w * b_.tau[i];
      }
    }
    std::vector<cd> H(static_cast<size_t>(b_.M) + 1), Hp(static_cast<size_t>(b_.M) + 1);
    for (int k = 0; k < K_; ++k) {
      const double om = p[2 + 4 * k], sg = p[3 + 4 * k], a = p[4 + 4 * k], bb = p[5 + 4 * k];
      const cd s(-sg, om), C(a, -bb);
      // H_m(s) = mean over j of e^{s (j - (m-1)/2) h}, and its s-derivative.
      for (int m = 1; m <= b_.M; ++m) {
        cd h(0, 0), hp(0, 0);
        for (int j = 0; j < m; ++j) {
          const double d = (j - 0.5 * (m - 1)) * b_.step;
          const cd e = std::exp(s * d);
          h += e;
          hp += d * e;
        }
        H[static_cast<size_t>(m)] = h / static_cast<double>(m);
        Hp[static_cast<size_t>(m)] = hp / static_cast<double>(m);
      }
      const cd stepf = std::exp(s * (b_.M * b_.step));
      cd z(1, 0);
      for (size_t i = 0; i < n; ++i) {
        const double tau = b_.tau[i];
        z = b_.cont[i] ? z * stepf : std::exp(s * tau);
        const size_t m = static_cast<size_t>(b_.m[i]);
        const cd E = H[m] * z;
        const double w = b_.sqrtm[i];
        r[i] += w * (C * E).real();
        if (J) {
          double* row = J + i * static_cast<size_t>(P) + 2 + 4 * k;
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
  const Blocks& b_;
  int K_, P_;
};

class ModelCost : public ceres::CostFunction {
 public:
  explicit ModelCost(const Model& m) : m_(m) {
    set_num_residuals(m.num_residuals());
    mutable_parameter_block_sizes()->push_back(m.num_params());
  }
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    m_.evaluate(p[0], r, J ? J[0] : nullptr);
    for (int i = 0; i < num_residuals(); ++i)
      if (!std::isfinite(r[i])) return false;
    return true;
  }

 private:
  const Model& m_;
};

/// Linear least squares for (c0, c1, a_k, b_k) with fixed (omega_k, sigma_k) on blocks [lo, hi).
Eigen::VectorXd linear_amplitudes(const Blocks& b, size_t lo, size_t hi, const std::vector<double>& om,
                                  const std::vector<double>& sg) {
  const int K = static_cast<int>(om.size());
  Eigen::MatrixXd A(static_cast<Eigen::Index>(hi - lo), 2 + 2 * K);
  Eigen::VectorXd y(static_cast<Eigen::Index>(hi - lo));
  for (size_t i = lo; i < hi; ++i) {
    const Eigen::Index r = static_cast<Eigen::Index>(i - lo);
    const double w = b.sqrtm[i], t = b.tau[i];
    A(r, 0) = w;
    A(r, 1) = w * t;
    for (int k = 0; k < K; ++k) {
      const double e = std::exp(-sg[static_cast<size_t>(k)] * t);
      A(r, 2 + 2 * k) = w * e * std::cos(om[static_cast<size_t>(k)] * t);
      A(r, 3 + 2 * k) = w * e * std::sin(om[static_cast<size_t>(k)] * t);
    }
    y[r] = w * b.mean[i];
  }
  return A.colPivHouseholderQr().solve(y);
}

}  // namespace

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

DampedSinusoidFit fit_damped_sinusoids(const Signal& s, const SignalLayout& L,
                                       const std::vector<DampedSinusoidStart>& start,
                                       const DampedSinusoidOptions& o) {
  if (start.empty()) throw std::invalid_argument("damped sinusoid fit: no starting frequency");
  const int K = static_cast<int>(start.size());
  double fmax = 0;
  for (const auto& st : start) {
    if (!(st.f_hz > 0)) throw std::invalid_argument("damped sinusoid fit: starting frequencies must be positive");
    fmax = std::max(fmax, st.f_hz);
  }
  const double dt = L.step_s;
  const int M = std::max(1, static_cast<int>(std::floor(1.0 / (fmax * dt * o.blocks_per_period))));
  const double f_ref = 0.5 * static_cast<double>(s.frame.front() + s.frame.back());
  const Blocks b = make_blocks(s, L, M, f_ref);
  const int P = 2 + 4 * K;
  if (static_cast<int>(b.tau.size()) < 2 * P)
    throw std::invalid_argument("damped sinusoid fit: too few samples for " + std::to_string(K) + " modes");

  // Start: sigma from the amplitudes of the two halves, then the linear parameters.
  std::vector<double> om(static_cast<size_t>(K)), sg(static_cast<size_t>(K), 0.0);
  for (int k = 0; k < K; ++k) om[static_cast<size_t>(k)] = 2 * M_PI * start[static_cast<size_t>(k)].f_hz;
  const size_t half = static_cast<size_t>(std::lower_bound(b.tau.begin(), b.tau.end(), 0.0) - b.tau.begin());
  const bool halves_ok = half >= static_cast<size_t>(2 * P) && b.tau.size() - half >= static_cast<size_t>(2 * P);
  Eigen::VectorXd x1, x2;
  double t1 = 0, t2 = 0;
  if (halves_ok) {
    x1 = linear_amplitudes(b, 0, half, om, sg);
    x2 = linear_amplitudes(b, half, b.tau.size(), om, sg);
    for (size_t i = 0; i < half; ++i) t1 += b.tau[i];
    for (size_t i = half; i < b.tau.size(); ++i) t2 += b.tau[i];
    t1 /= static_cast<double>(half);
    t2 /= static_cast<double>(b.tau.size() - half);
  }
  for (int k = 0; k < K; ++k) {
    const size_t ku = static_cast<size_t>(k);
    double sgk = start[ku].sigma_per_s;
    if (sgk < 0) {
      sgk = 0;
      if (halves_ok) {
        const double A1 = std::hypot(x1[2 + 2 * k], x1[3 + 2 * k]), A2 = std::hypot(x2[2 + 2 * k], x2[3 + 2 * k]);
        const double est = std::log(A1 / A2) / (t2 - t1);
        if (std::isfinite(est)) sgk = std::clamp(est, 0.0, 0.3 * om[ku]);
      }
    }
    sg[ku] = sgk;
  }
  const Eigen::VectorXd lin = linear_amplitudes(b, 0, b.tau.size(), om, sg);
  std::vector<double> p(static_cast<size_t>(P));
  p[0] = lin[0];
  p[1] = lin[1];
  for (int k = 0; k < K; ++k) {
    p[static_cast<size_t>(2 + 4 * k)] = om[static_cast<size_t>(k)];
    p[static_cast<size_t>(3 + 4 * k)] = sg[static_cast<size_t>(k)];
    p[static_cast<size_t>(4 + 4 * k)] = lin[2 + 2 * k];
    p[static_cast<size_t>(5 + 4 * k)] = lin[3 + 2 * k];
  }

  const Model model(b, K);
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  problem.AddResidualBlock(new ModelCost(model), nullptr, p.data());
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = 1e-14;
  so.parameter_tolerance = 1e-12;
  so.gradient_tolerance = 1e-16;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);

  // Covariance s^2 (J^T J)^-1 at the solution.
  const size_t n = b.tau.size();
  std::vector<double> r(n), Jv(n * static_cast<size_t>(P));
  model.evaluate(p.data(), r.data(), Jv.data());
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(
      Jv.data(), static_cast<Eigen::Index>(n), P);
  const Eigen::Map<const Eigen::VectorXd> rv(r.data(), static_cast<Eigen::Index>(n));
  const double dof = static_cast<double>(n) - P;
  const double s2 = rv.squaredNorm() / dof;
  Eigen::MatrixXd JtJ = Eigen::MatrixXd::Zero(P, P);
  JtJ.selfadjointView<Eigen::Lower>().rankUpdate(J.transpose());
  JtJ = JtJ.selfadjointView<Eigen::Lower>();
  // Scale to unit diagonal before inverting (columns differ by orders of magnitude).
  const Eigen::VectorXd d = JtJ.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd Sn = d.asDiagonal() * JtJ * d.asDiagonal();
  const Eigen::MatrixXd cov = s2 * (d.asDiagonal() * Sn.ldlt().solve(Eigen::MatrixXd::Identity(P, P)) * d.asDiagonal());

  DampedSinusoidFit f;
  f.t_ref_s = s.t_s.front() + (f_ref - static_cast<double>(s.frame.front())) * dt;
  f.offset = p[0];
  f.slope_per_s = p[1];
  f.noise_std = std::sqrt(s2);
  f.block_length = M;
  f.blocks = static_cast<int>(n);
  f.iterations = static_cast<int>(summary.iterations.size());
  f.converged = summary.termination_type == ceres::CONVERGENCE;
  const double t_first = s.t_s.front() - f.t_ref_s;
  for (int k = 0; k < K; ++k) {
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
    f.modes.push_back(m);
  }
  std::sort(f.modes.begin(), f.modes.end(), [](const FittedMode& x, const FittedMode& y) { return x.f_hz < y.f_hz; });
  return f;
}

}  // namespace flexid::identify
