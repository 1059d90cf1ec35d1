#include "flexid/identify/cantilever_frequency.h"

#include <cmath>
#include <stdexcept>

namespace flexid::identify {

double cantilever_frequency_determinant(double lambda, double mu, double j) {
  // Divide the hyperbolic functions by cosh so that nothing overflows: ch -> 1, sh -> tanh.
  const double ch = 1.0, sh = std::tanh(lambda), ic = 1.0 / std::cosh(lambda);
  const double c = std::cos(lambda) * ic, s = std::sin(lambda) * ic;
  const double l3 = j * lambda * lambda * lambda, l1 = mu * lambda;
  const double a11 = (ch + c) - l3 * (sh + s), a12 = (sh + s) - l3 * (ch - c);
  const double a21 = (sh - s) + l1 * (ch - c), a22 = (ch + c) + l1 * (sh - s);
  return a11 * a22 - a12 * a21;
}

std::vector<double> cantilever_frequency_parameters(double mu, double j, int count) {
  if (!(mu >= 0.0) || !(j >= 0.0)) throw std::invalid_argument("frequency equation: mu and j must be >= 0");
  std::vector<double> roots;
  const double step = 1.0e-3;
  double a = 1.0e-6, fa = cantilever_frequency_determinant(a, mu, j);
  while (static_cast<int>(roots.size()) < count) {
    const double b = a + step;
    const double fb = cantilever_frequency_determinant(b, mu, j);
    if (fa == 0.0) {
      roots.push_back(a);
    } else if (fa * fb < 0.0) {
      double lo = a, hi = b, flo = fa;
      for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
        const double mid = 0.5 * (lo + hi), fm = cantilever_frequency_determinant(mid, mu, j);
        if ((fm < 0.0) == (flo < 0.0)) {
          lo = mid;
          flo = fm;
        } else {
          hi = mid;
        }
      }
      roots.push_back(0.5 * (lo + hi));
    }
    a = b;
    fa = fb;
    if (a > 1.0e4) throw std::runtime_error("frequency equation: roots not found below lambda = 1e4");
  }
  return roots;
}

}  // namespace flexid::identify
