// Natural frequencies of a uniform Euler–Bernoulli cantilever with a tip mass and rotary inertia.
#pragma once

#include <vector>

namespace flexid::identify {

/// The roots lambda = beta L of the clamped-free frequency equation with a tip body, for the mass
/// ratio mu = M / (rho A L) and the inertia ratio j = J / (rho A L^3) (J about the attachment point):
///   | (ch + c) - j lambda^3 (sh + s)    (sh + s) - j lambda^3 (ch - c) |
///   | (sh - s) + mu lambda (ch - c)     (ch + c) + mu lambda (sh - s)  |  = 0,
/// ch = cosh lambda, c = cos lambda, sh = sinh lambda, s = sin lambda. It follows from
/// W = A (cosh bx - cos bx) + B (sinh bx - sin bx) and the tip conditions EI W'' = J w^2 W',
/// EI W''' = -M w^2 W; mu = j = 0 gives 1 + cosh lambda cos lambda = 0. Then
///   omega_k = lambda_k^2 sqrt(E I / (rho A L^4)).
/// Returns the `count` lowest roots, ascending. Throws std::invalid_argument for mu < 0 or j < 0.
std::vector<double> cantilever_frequency_parameters(double mu, double j, int count);

/// The determinant above divided by cosh(lambda)^2 (bounded for large lambda), for tests.
double cantilever_frequency_determinant(double lambda, double mu, double j);

}  // namespace flexid::identify
