// The plate element's double path: elastic forces and the membrane and bending parts of the tangent
// on stacked shape matrices (no heap allocation). The element's coordinates as E (16 x 3,
// E(m, c) = e[3m + c]), every sample's r_i = S_i E in one product, every bending point's by sum
// factorisation over the tensor-product shape functions (bending_rows), and the
// tangent assembled component-major (index 16 c + m), block (d, c), d >= c, as Ctot^T Y with
// Y = blockdiag(H_dc at each point) Ctot, the membrane part as F^T F with F = U G (Qm = U^T U); the
// lower triangle is mirrored into the dof-major output.
#include <array>
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "flexid/ancf/hermite.h"
#include "flexid/ancf/plate_element.h"
#include "plate_element_kernels.h"

namespace flexid::ancf {

using plate_kernels::sample_strain;
using plate_kernels::to_dof_major;

void PlateElement::setup_stacked() {
  const int ns = static_cast<int>(samples_.size()), ng = static_cast<int>(bending_.size());
  ms1_.resize(ns, 16);
  ms2_.resize(ns, 16);
  ms1t_.resize(16, ns);
  ms2t_.resize(16, ns);
  for (int i = 0; i < ns; ++i) {
    ms1_.row(i) = samples_[i].s.row(0);
    ms2_.row(i) = samples_[i].s.row(1);
    ms1t_.col(i) = samples_[i].s.row(0).transpose();
    ms2t_.col(i) = samples_[i].s.row(1).transpose();
  }
  kind_counts_ = {0, 0, 0};
  for (int i = 0; i < ns; ++i) {
    // slope_samples relies on the order setup_membrane gives: every eps_11, then eps_22, then eps_12.
    if (i > 0 && samples_[i].kind < samples_[i - 1].kind) throw std::logic_error("PlateElement: samples out of order");
    ++kind_counts_[samples_[i].kind];
  }
  hess_a_.resize(16, ns);
  hess_b_.resize(16, ns);
  for (int i = 0; i < ns; ++i) {
    hess_a_.col(i) = samples_[i].kind == 1 ? ms2t_.col(i) : ms1t_.col(i);
    hess_b_.col(i) = samples_[i].kind == 0 ? ms1t_.col(i) : ms2t_.col(i);
  }
  // The bending points' shape rows as tensor products (sum factorisation in bending_rows): the beam
  // functions s, s', s'' at the Gauss abscissae along p1 (length a) and along p2 (width b).
  const GaussRule gb = GaussRule::points(integration_.bending_points);
  for (int d = 0; d < 3; ++d) {
    bend_p1_[d].resize(gb.n, 4);
    bend_p2_[d].resize(gb.n, 4);
  }
  for (int i = 0; i < gb.n; ++i) {
    const HermiteShape h1 = HermiteShape::at(gb.xi[i], a_), h2 = HermiteShape::at(gb.xi[i], b_);
    for (int k = 0; k < 4; ++k) {
      bend_p1_[0](i, k) = h1.s[k], bend_p1_[1](i, k) = h1.ds[k], bend_p1_[2](i, k) = h1.d2s[k];
      bend_p2_[0](i, k) = h2.s[k], bend_p2_[1](i, k) = h2.ds[k], bend_p2_[2](i, k) = h2.d2s[k];
    }
  }
  bend_c_.resize(5 * ng, 16);
  for (int g = 0; g < ng; ++g) bend_c_.middleRows<5>(5 * g) = bending_[g].s.middleRows<5>(1);
  const Eigen::LLT<Eigen::MatrixXd> llt(membrane_energy_);
  membrane_chol_ok_ = llt.info() == Eigen::Success;
  if (!membrane_chol_ok_) return;
  // U's nonzeros row by row (row j of U is column j of U^T): Qm couples eps_11 with eps_22 only, so
  // most of the triangle is exactly zero (72 of 231 entries at the default integration).
  const Eigen::MatrixXd u = llt.matrixU();
  membrane_u_start_.assign(1, 0);
  membrane_u_index_.clear();
  membrane_u_value_.clear();
  for (int j = 0; j < ns; ++j) {
    for (int i = j; i < ns; ++i)
      if (u(j, i) != 0.0) {
        membrane_u_index_.push_back(i);
        membrane_u_value_.push_back(u(j, i));
      }
    membrane_u_start_.push_back(static_cast<int>(membrane_u_index_.size()));
  }
}

void PlateElement::split_forces(const Vector48<double>& e, Vector48<double>* forces, Matrix48* membrane_stiffness,
                                Matrix48* bending_stiffness) const {
  const Eigen::Matrix<double, 16, 3> E = Eigen::Map<const Eigen::Matrix<double, 3, 16>>(e.data()).transpose();
  Eigen::Matrix<double, 48, 1> f;  // component-major forces
  Matrix48 K;                        // component-major tangent, lower triangle
  const bool km = membrane_stiffness != nullptr, kb = bending_stiffness != nullptr;
  const bool same = membrane_stiffness == bending_stiffness;
  if (km || kb) K.setZero();
  split_membrane(E, forces ? &f : nullptr, km ? &K : nullptr);
  if (km && !same) {
    to_dof_major(K, membrane_stiffness);
    K.setZero();
  }
  if (!forces && !kb) return;
  split_bending(E, forces ? &f : nullptr, kb ? &K : nullptr);
  if (forces)
    for (int m = 0; m < 16; ++m)
      for (int c = 0; c < 3; ++c) (*forces)[3 * m + c] = f[16 * c + m];
  if (kb) to_dof_major(K, bending_stiffness);
}

void PlateElement::slope_samples(const Eigen::Matrix<double, 16, 3>& E, SampleRows* R1, SampleRows* R2) const {
  // The samples come as eps_11 (n0 of them), eps_22 (n1), eps_12 (n2): eps_11 needs only r_1, eps_22
  // only r_2 (the rows no strain reads are zero). Products with 3 columns: coefficient-based
  // (lazyProduct), faster than GEMM's packing here.
  const int ns = static_cast<int>(samples_.size()), n0 = kind_counts_[0], n1 = kind_counts_[1], n2 = kind_counts_[2];
  R1->resize(ns, 3);
  R2->resize(ns, 3);
  R1->topRows(n0).noalias() = ms1_.topRows(n0).lazyProduct(E);
  R1->middleRows(n0, n1).setZero();
  R1->bottomRows(n2).noalias() = ms1_.bottomRows(n2).lazyProduct(E);
  R2->topRows(n0).setZero();
  R2->bottomRows(n1 + n2).noalias() = ms2_.bottomRows(n1 + n2).lazyProduct(E);
}

void PlateElement::split_membrane(const Eigen::Matrix<double, 16, 3>& E, Eigen::Matrix<double, 48, 1>* f,
                                  Matrix48* K) const {
  const int ns = static_cast<int>(samples_.size());
  using SampleVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxSamples, 1>;
  SampleRows R1, R2;
  slope_samples(E, &R1, &R2);
  SampleVec z(ns);
  for (int i = 0; i < ns; ++i) z[i] = sample_strain<double>(samples_[i].kind, R1.row(i).transpose(), R2.row(i).transpose());
  const SampleVec sz = membrane_energy_ * z;
  // Gt(16 c + m, i) = d z_i / d e_(3m + c) = alpha_ic S1_im + beta_ic S2_im (G transposed: its
  // columns are contiguous).
  Eigen::Matrix<double, 48, Eigen::Dynamic, 0, 48, kMaxSamples> Gt(48, ns);
  for (int i = 0; i < ns; ++i) {
    const int kind = samples_[i].kind;
    for (int c = 0; c < 3; ++c) {
      auto g = Gt.col(i).segment<16>(16 * c);
      if (kind == 0) {
        g = R1(i, c) * ms1t_.col(i);
      } else if (kind == 1) {
        g = R2(i, c) * ms2t_.col(i);
      } else {
        g = (0.5 * R2(i, c)) * ms1t_.col(i) + (0.5 * R1(i, c)) * ms2t_.col(i);
      }
    }
  }
  if (f) f->noalias() = Gt * sz;
  if (K) {
    if (membrane_chol_ok_) {
      // G^T Qm G = (U G)^T (U G) with Qm = U^T U, U's nonzeros only.
      Eigen::Matrix<double, 48, Eigen::Dynamic, 0, 48, kMaxSamples> Ft(48, ns);
      for (int j = 0; j < ns; ++j) {
        auto fj = Ft.col(j);
        const int k0 = membrane_u_start_[j], k1 = membrane_u_start_[j + 1];
        fj = membrane_u_value_[k0] * Gt.col(membrane_u_index_[k0]);
        for (int k = k0 + 1; k < k1; ++k) fj += membrane_u_value_[k] * Gt.col(membrane_u_index_[k]);
      }
      K->selfadjointView<Eigen::Lower>().rankUpdate(Ft);
    } else {
      const Eigen::Matrix<double, 48, Eigen::Dynamic, 0, 48, kMaxSamples> QGt = Gt * membrane_energy_;
      K->noalias() += QGt * Gt.transpose();
    }
    // sum_i sz_i d2 z_i on the three diagonal blocks: Hs = X + X^T, X = sum_i sz_i/2 a_i b_i^T with
    // (a_i, b_i) = (S1_i, S1_i) for eps_11, (S2_i, S2_i) for eps_22, (S1_i, S2_i) for eps_12.
    Eigen::Matrix<double, 16, Eigen::Dynamic, 0, 16, kMaxSamples> Wt(16, ns);
    for (int i = 0; i < ns; ++i) Wt.col(i) = (0.5 * sz[i]) * hess_b_.col(i);
    Eigen::Matrix<double, 16, 16> X;
    X.noalias() = hess_a_ * Wt.transpose();
    const Eigen::Matrix<double, 16, 16> Hs = X + X.transpose();
    for (int c = 0; c < 3; ++c) K->block<16, 16>(16 * c, 16 * c) += Hs;
  }
}

PlateElement::BendingRows PlateElement::bending_rows(const Eigen::Matrix<double, 16, 3>& E) const {
  // Row 5 (n i + j) + r is sum_kl A_r(xi_i)_k B_r(eta_j)_l E_(m(k, l)) for the row's pair of beam
  // derivatives (A_r, B_r): (s', s), (s, s'), (s'', s), (s, s''), (s', s'). First P_a = A_a Er over k
  // for each A, then the sums over l: about 2.5 times fewer multiply-adds than bend_c_ E.
  static constexpr int kA[5] = {1, 0, 2, 0, 1}, kB[5] = {0, 1, 0, 2, 1};
  const int n = static_cast<int>(bend_p1_[0].rows());
  Eigen::Matrix<double, 4, 12> Er;  // Er(k, 3 l + c) = E(m(k, l), c)
  for (int m = 0; m < 16; ++m) Er.block<1, 3>(index_p1(m), 3 * index_p2(m)) = E.row(m);
  Eigen::Matrix<double, Eigen::Dynamic, 12, Eigen::RowMajor, 5, 12> P[3];
  for (int a = 0; a < 3; ++a) P[a].noalias() = bend_p1_[a].lazyProduct(Er);
  BendingRows X(5 * n * n, 3);
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < 5; ++r) {
      const Eigen::Map<const Eigen::Matrix<double, 4, 3, Eigen::RowMajor>> Pi(P[kA[r]].row(i).data());
      const Eigen::Matrix<double, Eigen::Dynamic, 3, 0, 5, 3> Y = bend_p2_[kB[r]].lazyProduct(Pi);
      for (int j = 0; j < n; ++j) X.row(5 * (n * i + j) + r) = Y.row(j);
    }
  return X;
}

void PlateElement::split_bending(const Eigen::Matrix<double, 16, 3>& E, Eigen::Matrix<double, 48, 1>* f,
                                 Matrix48* K) const {
  using V3 = Eigen::Vector3d;
  const int ng = static_cast<int>(bending_.size());
  const BendingRows X = bending_rows(E);  // row 5 g + k: x_k at point g
  Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxBendingRows, 3> grad(5 * ng, 3);
  std::array<BendingMatrix, 6> Y;  // pairs (d, c), d >= c: (0,0) (1,0) (2,0) (1,1) (2,1) (2,2)
  static constexpr int kPairD[6] = {0, 1, 2, 1, 2, 2}, kPairC[6] = {0, 0, 0, 1, 1, 2};
  if (K)
    for (BendingMatrix& y : Y) y.resize(5 * ng, 16);
  for (int g = 0; g < ng; ++g) {
    const double w = bending_[g].w;
    V3 x[5];
    for (int k = 0; k < 5; ++k) x[k] = X.row(5 * g + k).transpose();
    const plate_kernels::Curvature<double> c = plate_kernels::curvature_at(x);
    const V3 Mv = w * (bend_ * c.kappa);
    const Eigen::Matrix<double, 15, 1> gr = c.G * Mv;
    for (int k = 0; k < 5; ++k) grad.row(5 * g + k) = gr.segment<3>(3 * k).transpose();
    if (!K) continue;
    Eigen::Matrix<double, 15, 15> H = (c.G * (w * bend_)) * c.G.transpose();
    plate_kernels::add_curvature_hessian(x, c, Mv, &H);
    const auto C = bend_c_.middleRows<5>(5 * g);
    for (int p = 0; p < 6; ++p) {
      Eigen::Matrix<double, 5, 5> Hdc;
      for (int a = 0; a < 5; ++a)
        for (int b = 0; b < 5; ++b) Hdc(a, b) = H(3 * a + kPairD[p], 3 * b + kPairC[p]);
      Y[p].middleRows<5>(5 * g).noalias() = Hdc * C;
    }
  }
  if (f) Eigen::Map<Eigen::Matrix<double, 16, 3>>(f->data()).noalias() += bend_c_.transpose().lazyProduct(grad);
  if (!K) return;
  for (int p = 0; p < 6; ++p) K->block<16, 16>(16 * kPairD[p], 16 * kPairC[p]).noalias() += bend_c_.transpose() * Y[p];
}

}  // namespace flexid::ancf
