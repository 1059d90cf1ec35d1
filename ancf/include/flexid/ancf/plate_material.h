// The plate's elastic material: orthotropic, its axes along the plate's length and width.
#pragma once

namespace flexid::ancf {

/// An orthotropic material with its axes along the plate's p1 (length) and p2 (width) directions:
/// Young's moduli E11, E22 [Pa], in-plane shear modulus E12 = G12 [Pa], Poisson ratio nu12 (and
/// nu21 = nu12 E22 / E11, the paper's E11 nu21 = E22 nu12).
struct PlateMaterial {
  double E11_pa = 0.0;
  double E22_pa = 0.0;
  double E12_pa = 0.0;
  double nu12 = 0.0;

  static PlateMaterial isotropic(double E_pa, double nu) { return {E_pa, E_pa, E_pa / (2.0 * (1.0 + nu)), nu}; }
  double nu21() const { return nu12 * E22_pa / E11_pa; }
  /// Throws std::invalid_argument unless the moduli are positive and 1 - nu12 nu21 > 0.
  void validate() const;
  /// E11, E22 and E12 times factor (the ratios, and an isotropic material's nu, unchanged).
  void scale_moduli(double factor) {
    E11_pa *= factor;
    E22_pa *= factor;
    E12_pa *= factor;
  }
};

}  // namespace flexid::ancf
