// SPDX-License-Identifier: Apache-2.0
#pragma once
// The time-loop error and its gradient with respect to the controller (Der, Hesse, Martius 2006).
//
// clang-format off
//   controller   y = g(z), z = C x + h, g = tanh                 (Eq. 1, 2)
//   Jacobian     L = A diag(g'(z)) C, g' = 1 - y^2               (n x n; Sec. 2, learning rule)
//   error        E = xi^T (L L^T + reg I)^-1 xi                   (Eq. 8; reg = 0: the paper's form)
//   gradient     u = (L L^T + reg I)^-1 xi, v = L^T u, mu = A^T u,
//                zeta = g' .* mu, rho = C v, k = zeta .* rho .* y
//                dC = eps_c (zeta v^T - 2 k x^T),  dh = -2 eps_c k  (Eq. 11)
// clang-format on
//
// dC and dh equal -eps_c/2 times the exact gradient of E(C, h) when y = tanh(C x + h) is the
// controller output for the previous sensor vector x and xi is held fixed (also for reg > 0).
// Shapes: C is m x n, A is n x m, x and xi have n entries, y has m. All quantities are unitless.

#include <Eigen/Core>

#include "kernels/padded_linear_algebra.hpp"

namespace hk::controller {

class TimeLoopError {
 public:
  // Preallocates every buffer for n sensors and m motors; n, m >= 1.
  TimeLoopError(int sensors, int motors);

  // Computes E for the given state, with a square-root-free Cholesky factorisation of
  // L L^T + reg I (padded_linear_algebra.hpp) that solves for xi on the way. Returns false when
  // that matrix is not positive definite to working precision (L L^T singular and reg = 0):
  // then error() is +infinity and apply_controller_step() must not be called. Real-time safe:
  // no allocation, no throw. Preconditions: shapes as above, finite.
  bool evaluate(const Eigen::MatrixXd& C, const Eigen::MatrixXd& A, const Eigen::VectorXd& y,
                const Eigen::VectorXd& xi, double reg);

  // E of the last evaluate().
  double error() const { return error_; }
  // v = L^T (L L^T + reg I)^-1 xi of the last evaluate(): the input shift of Eq. 5-7.
  const Eigen::VectorXd& input_shift() const { return v_; }

  // Eq. 11 for the state of the last successful evaluate() (its C, A and y), applied in place:
  // C += clip(dC), h += clip(dh), each element clipped to [-clip_c, clip_c] (clip_c = 0: no
  // clipping); x is the sensor vector that produced y. Returns false, changing nothing, when the
  // update would not be finite. Real-time safe: no allocation, no throw; one pass over C.
  bool apply_controller_step(const Eigen::VectorXd& x, const Eigen::VectorXd& y, double eps_c,
                             double clip_c, Eigen::MatrixXd& C, Eigen::VectorXd& h);

  // Floating-point operations of evaluate() + apply_controller_step() as implemented here.
  static double flops(int sensors, int motors);

 private:
  Eigen::VectorXd g_prime_;         // m
  padded::PaddedMatrix a_;          // A diag(g') of the last evaluate(), n x m
  padded::PaddedMatrix l_;          // L, n x n
  padded::PaddedMatrix q_;          // L L^T + reg I, then its factor G; xi (then z) below it
  Eigen::VectorXd inverse_pivots_;  // n, 1 / d_j of the factorisation
  padded::PaddedVector u_;          // n (padded)
  Eigen::VectorXd v_;               // n
  Eigen::VectorXd zeta_;            // m
  Eigen::VectorXd rho_;             // m
  Eigen::VectorXd k_;               // m
  double error_ = 0.0;
};

}  // namespace hk::controller
