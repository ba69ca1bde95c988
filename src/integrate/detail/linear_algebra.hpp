#pragma once
/// Small dense linear algebra of the engine: its vector and matrix types (at most kMaxDof,
/// on the stack), the real roots of a quadratic on a step, and a Cholesky solve of the
/// small effective stiffnesses of event location's probe steps.

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <cmath>

#include "bridgepound/model/model.hpp"

namespace bridgepound::integrate::detail {

using model::kGround;
using model::kMaxDof;

using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxDof>;
using Ldlt = Eigen::LDLT<Mat>;

/// Real roots of A s^2 + B s + C = 0 on a step of length h (a linear equation where the
/// quadratic term is negligible over the step), by the cancellation-free formula.
[[gnu::noinline]] inline int quadratic_roots(double A, double B, double C, double h, double roots[2]) {
  int n = 0;
  if (std::abs(A) * h < 1e-12 * (std::abs(B) + std::abs(C) / h)) {
    if (B != 0.0) roots[n++] = -C / B;
    return n;
  }
  const double disc = B * B - 4.0 * A * C;
  if (disc < 0.0) return 0;
  const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
  if (q != 0.0) roots[n++] = C / q;
  roots[n++] = q / A;
  return n;
}

/// Solves the symmetric positive definite system A x = b of a small state (r <= 3) by
/// Cholesky on the stack: the probe steps of event location have a new step length, so a
/// new effective stiffness, each time. Returns false where A is not positive definite.
inline bool solve_small_spd(const Mat& A, const Vec& b, Vec& x) {
  const int r = static_cast<int>(A.rows());
  double L[3][3] = {};
  for (int j = 0; j < r; ++j) {
    double d = A(j, j);
    for (int k = 0; k < j; ++k) d -= L[j][k] * L[j][k];
    if (!(d > 0.0)) return false;
    L[j][j] = std::sqrt(d);
    for (int i = j + 1; i < r; ++i) {
      double v = A(i, j);
      for (int k = 0; k < j; ++k) v -= L[i][k] * L[j][k];
      L[i][j] = v / L[j][j];
    }
  }
  double z[3];
  for (int i = 0; i < r; ++i) {
    double v = b(i);
    for (int k = 0; k < i; ++k) v -= L[i][k] * z[k];
    z[i] = v / L[i][i];
  }
  x.resize(r);
  for (int i = r - 1; i >= 0; --i) {
    double v = z[i];
    for (int k = i + 1; k < r; ++k) v -= L[k][i] * x(k);
    x(i) = v / L[i][i];
  }
  return true;
}

}  // namespace bridgepound::integrate::detail
