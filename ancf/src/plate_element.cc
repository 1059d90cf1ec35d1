// The plate element: shape functions, mass and gravity, the assumed membrane strains, strain energy.
#include "flexid/ancf/plate_element.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "flexid/ancf/hermite.h"
#include "plate_element_kernels.h"
#include "scalar_instantiation.h"

namespace flexid::ancf {

using plate_kernels::combine_slopes;
using plate_kernels::sample_strain;

void PlateMaterial::validate() const {
  if (!(E11_pa > 0.0 && E22_pa > 0.0 && E12_pa > 0.0))
    throw std::invalid_argument("plate material: E11, E22 and E12 must be positive");
  if (!(nu12 > -1.0 && 1.0 - nu12 * nu21() > 0.0))
    throw std::invalid_argument("plate material: Poisson ratios must satisfy 1 - nu12 nu21 > 0");
}

namespace {
std::array<double, 5> lagrange(const GaussRule& g, double x) {
  std::array<double, 5> l{};
  for (int i = 0; i < g.n; ++i) {
    l[i] = 1.0;
    for (int j = 0; j < g.n; ++j)
      if (j != i) l[i] *= (x - g.xi[j]) / (g.xi[i] - g.xi[j]);
  }
  return l;
}

Eigen::Matrix4d beam_mass(double l) {
  Eigen::Matrix4d m;  // int_0^l s_i s_j dx of the Hermite beam
  m << 156, 22 * l, 54, -13 * l, 22 * l, 4 * l * l, 13 * l, -3 * l * l, 54, 13 * l, 156, -22 * l, -13 * l,
      -3 * l * l, -22 * l, 4 * l * l;
  return m * (l / 420.0);
}

template <typename T>
T quadratic(const Eigen::Matrix3d& A, const Vec3<T>& x) {
  T q(0.0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) q += A(i, j) * x[i] * x[j];
  return q;
}
}  // namespace

PlateElement::PlateElement(double a_m, double b_m, double h_m, double density_kg_m3, const PlateMaterial& material,
                           PlateIntegration integration)
    : a_(a_m), b_(b_m), h_(h_m), mu_(density_kg_m3 * h_m), integration_(integration) {
  if (!(a_ > 0.0 && b_ > 0.0 && h_ > 0.0 && density_kg_m3 > 0.0))
    throw std::invalid_argument("plate element: sizes and density must be positive");
  material.validate();
  const double nu21 = material.nu21(), den = 1.0 - material.nu12 * nu21, h3 = h_ * h_ * h_;
  const double D11 = material.E11_pa * h3 / (12.0 * den), D22 = material.E22_pa * h3 / (12.0 * den);
  const double D12 = material.E12_pa * h3 / 6.0, D1122 = 0.5 * (D11 * nu21 + D22 * material.nu12);
  bend_ << D11, D1122, 0, D1122, D22, 0, 0, 0, 2.0 * D12;
  memb_ = (12.0 / (h_ * h_)) * bend_;
  memb_(2, 2) = 4.0 * material.E12_pa * h_;
  setup_membrane();
  const GaussRule gb = GaussRule::points(integration.bending_points);
  for (int i = 0; i < gb.n; ++i)
    for (int j = 0; j < gb.n; ++j) bending_.push_back({shape(gb.xi[i], gb.xi[j]), a_ * b_ * gb.weight[i] * gb.weight[j]});
  setup_stacked();
  // Mass matrix and gravity as tensor products of the beam's integrals of s_k s_k' and s_k.
  const Eigen::Matrix4d m1 = beam_mass(a_), m2 = beam_mass(b_);
  const Eigen::Vector4d w1(a_ / 2, a_ * a_ / 12, a_ / 2, -a_ * a_ / 12), w2(b_ / 2, b_ * b_ / 12, b_ / 2, -b_ * b_ / 12);
  mass_.setZero();
  for (int m = 0; m < 16; ++m) {
    const int k = index_p1(m), l = index_p2(m);
    gravity_weight_[m] = mu_ * w1[k] * w2[l];
    for (int n = 0; n < 16; ++n)
      mass_.block<3, 3>(3 * m, 3 * n) = (mu_ * m1(k, index_p1(n)) * m2(l, index_p2(n))) * Eigen::Matrix3d::Identity();
  }
}

PlateElement::Shape PlateElement::shape(double xi, double eta) const {
  const HermiteShape h1 = HermiteShape::at(xi, a_), h2 = HermiteShape::at(eta, b_);
  Shape s;
  for (int m = 0; m < 16; ++m) {
    const int k = index_p1(m), l = index_p2(m);
    s(0, m) = h1.s[k] * h2.s[l];
    s(1, m) = h1.ds[k] * h2.s[l];
    s(2, m) = h1.s[k] * h2.ds[l];
    s(3, m) = h1.d2s[k] * h2.s[l];
    s(4, m) = h1.s[k] * h2.d2s[l];
    s(5, m) = h1.ds[k] * h2.ds[l];
  }
  return s;
}

Vector48<double> PlateElement::gravity_forces(const Eigen::Vector3d& g) const {
  Vector48<double> q;
  for (int m = 0; m < 16; ++m) q.segment<3>(3 * m) = gravity_weight_[m] * g;
  return q;
}

void PlateElement::setup_membrane() {
  const GaussRule ga = GaussRule::points(integration_.membrane_along);
  const GaussRule gc = GaussRule::points(integration_.membrane_across);
  const GaussRule gs = GaussRule::points(integration_.shear_points);
  const double area = a_ * b_;
  std::vector<double> w;
  auto add = [&](const GaussRule& g1, const GaussRule& g2, int kind) {
    for (int j = 0; j < g2.n; ++j)
      for (int i = 0; i < g1.n; ++i) {
        samples_.push_back({shape(g1.xi[i], g2.xi[j]).middleRows<2>(1), kind});
        w.push_back(area * g1.weight[i] * g2.weight[j]);
      }
  };
  add(ga, gc, 0);
  add(gc, ga, 1);
  add(gs, gs, 2);
  const int n11 = ga.n * gc.n, ns = static_cast<int>(samples_.size());
  membrane_energy_.setZero(ns, ns);
  for (int i = 0; i < ns; ++i) membrane_energy_(i, i) = memb_(samples_[i].kind, samples_[i].kind) * w[i];
  // Cross term A12 int eps11~ eps22~: exact with ceil((na + nc - 1) / 2) points per direction.
  const GaussRule gx = GaussRule::points(std::min(5, (ga.n + gc.n) / 2));
  for (int p = 0; p < gx.n; ++p)
    for (int q = 0; q < gx.n; ++q) {
      const double wx = area * gx.weight[p] * gx.weight[q];
      const std::array<double, 5> la1 = lagrange(ga, gx.xi[p]), lc2 = lagrange(gc, gx.xi[q]);
      const std::array<double, 5> lc1 = lagrange(gc, gx.xi[p]), la2 = lagrange(ga, gx.xi[q]);
      for (int j1 = 0; j1 < gc.n; ++j1)
        for (int i1 = 0; i1 < ga.n; ++i1)
          for (int j2 = 0; j2 < ga.n; ++j2)
            for (int i2 = 0; i2 < gc.n; ++i2) {
              const int s11 = j1 * ga.n + i1, s22 = n11 + j2 * gc.n + i2;
              const double v = memb_(0, 1) * wx * la1[i1] * lc2[j1] * lc1[i2] * la2[j2];
              membrane_energy_(s11, s22) += v;
              membrane_energy_(s22, s11) += v;
            }
    }
}

template <typename T>
Vec3<T> PlateElement::membrane_strains(const Vector48<T>& e, double xi, double eta) const {
  const Shape s = shape(xi, eta);
  const Vec3<T> r1 = combine(s, 1, e), r2 = combine(s, 2, e);
  return Vec3<T>(0.5 * (r1.squaredNorm() - 1.0), 0.5 * (r2.squaredNorm() - 1.0), 0.5 * r1.dot(r2));
}

template <typename T>
Vec3<T> PlateElement::curvatures(const Vector48<T>& e, double xi, double eta) const {
  using std::sqrt;
  const Shape s = shape(xi, eta);
  const Vec3<T> n = cross(combine(s, 1, e), combine(s, 2, e));
  const T nn = n.squaredNorm(), inv3 = 1.0 / (nn * sqrt(nn));
  return Vec3<T>(combine(s, 3, e).dot(n) * inv3, combine(s, 4, e).dot(n) * inv3, combine(s, 5, e).dot(n) * inv3);
}

template <typename T>
VectorX<T> PlateElement::membrane_samples(const Vector48<T>& e) const {
  VectorX<T> z(static_cast<int>(samples_.size()));
  for (size_t i = 0; i < samples_.size(); ++i)
    z[static_cast<int>(i)] = sample_strain(samples_[i].kind, combine_slopes(samples_[i].s, 0, e), combine_slopes(samples_[i].s, 1, e));
  return z;
}

double PlateElement::max_abs_membrane_sample(const Vector48<double>& e) const {
  const Eigen::Matrix<double, 16, 3> E = Eigen::Map<const Eigen::Matrix<double, 3, 16>>(e.data()).transpose();
  SampleRows R1, R2;
  slope_samples(E, &R1, &R2);
  double m = 0.0;
  for (int i = 0; i < R1.rows(); ++i)
    m = std::max(m, std::abs(sample_strain<double>(samples_[i].kind, R1.row(i).transpose(), R2.row(i).transpose())));
  return m;
}

template <typename T>
T PlateElement::strain_energy(const Vector48<T>& e) const {
  T u(0.0);
  {
    const VectorX<T> z = membrane_samples(e);
    for (int i = 0; i < z.size(); ++i)
      for (int j = 0; j < z.size(); ++j) u += 0.5 * membrane_energy_(i, j) * z[i] * z[j];
  }
  for (const Point& g : bending_) {
    using std::sqrt;
    const Vec3<T> n = cross(combine(g.s, 1, e), combine(g.s, 2, e));
    const T nn = n.squaredNorm(), inv3 = 1.0 / (nn * sqrt(nn));
    const Vec3<T> k(combine(g.s, 3, e).dot(n) * inv3, combine(g.s, 4, e).dot(n) * inv3,
                    combine(g.s, 5, e).dot(n) * inv3);
    u += 0.5 * g.w * quadratic(bend_, k);
  }
  return u;
}

#define FLEXID_INSTANTIATE(T)                                                                    \
  template Vec3<T> PlateElement::membrane_strains<T>(const Vector48<T>&, double, double) const; \
  template Vec3<T> PlateElement::curvatures<T>(const Vector48<T>&, double, double) const;       \
  template VectorX<T> PlateElement::membrane_samples<T>(const Vector48<T>&) const;               \
  template T PlateElement::strain_energy<T>(const Vector48<T>&) const;
FLEXID_ANCF_FOR_EACH_SCALAR(FLEXID_INSTANTIATE)
#undef FLEXID_INSTANTIATE

}  // namespace flexid::ancf
