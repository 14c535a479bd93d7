// SPDX-License-Identifier: Apache-2.0
#include "time_loop_error.hpp"

#include <limits>

#include "hk/controller/clipped_updates.hpp"
#include "kernels/matrix_vector.hpp"

namespace hk::controller {
namespace {

// Whether a v^T - b x^T is finite in every element: all four vectors finite and no product
// large enough to overflow. Cheaper than checking the m x n result.
bool finite_outer_products(const Eigen::VectorXd& a, const Eigen::VectorXd& v,
                           const Eigen::VectorXd& b, const Eigen::VectorXd& x) {
  constexpr double kLimit = 1e150;  // kLimit^2 < max double / 2
  const auto largest = [](const Eigen::VectorXd& w) {
    return w.cwiseAbs().maxCoeff<Eigen::PropagateNaN>();
  };
  // All four maxima first (independent, so they overlap), then the comparisons, which NaN and
  // infinity fail too.
  const double la = largest(a);
  const double lv = largest(v);
  const double lb = largest(b);
  const double lx = largest(x);
  return la < kLimit && lv < kLimit && lb < kLimit && lx < kLimit;
}

}  // namespace

TimeLoopError::TimeLoopError(int sensors, int motors)
    : g_prime_(Eigen::VectorXd::Zero(motors)),
      a_(sensors, motors, sensors + 1),
      l_(sensors, sensors, sensors + 1),
      q_(sensors + 1, sensors),
      inverse_pivots_(Eigen::VectorXd::Ones(sensors)),
      u_(Eigen::VectorXd::Zero(q_.stride())),
      v_(Eigen::VectorXd::Zero(sensors)),
      zeta_(Eigen::VectorXd::Zero(motors)),
      rho_(Eigen::VectorXd::Zero(motors)),
      k_(Eigen::VectorXd::Zero(motors)) {}

bool TimeLoopError::evaluate(const Eigen::MatrixXd& C, const Eigen::MatrixXd& A,
                             const Eigen::VectorXd& y, const Eigen::VectorXd& xi, double reg) {
  const Eigen::Index n = xi.size();
  g_prime_ = 1.0 - y.array().square();
  a_.assign(A, g_prime_);  // A diag(g')
  padded::product(a_, C, l_);
  padded::lower_gram(l_, reg, q_);
  // xi rides along as row n: the factorisation turns it into z with (G D^-1) z = xi.
  for (Eigen::Index j = 0; j < n; ++j) q_(static_cast<int>(n), static_cast<int>(j)) = xi(j);
  if (!padded::ldlt_in_place(q_, inverse_pivots_)) {
    error_ = std::numeric_limits<double>::infinity();
    return false;
  }
  double error = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const double z_j = q_(static_cast<int>(n), static_cast<int>(j));
    u_(j) = z_j;
    error += z_j * z_j * inverse_pivots_(j);
  }
  error_ = error;                                    // Eq. 8: xi^T Q^-1 xi = z^T D^-1 z
  padded::ldlt_back_solve(q_, inverse_pivots_, u_);  // u = (L L^T + reg I)^-1 xi
  padded::transposed_product(l_, u_, v_);
  return true;
}

bool TimeLoopError::apply_controller_step(const Eigen::VectorXd& x, const Eigen::VectorXd& y,
                                          double eps_c, double clip_c, Eigen::MatrixXd& C,
                                          Eigen::VectorXd& h) {
  padded::transposed_product(a_, u_, zeta_);  // zeta = diag(g') A^T u = g' .* mu
  multiply(C, v_, rho_);
  k_ = zeta_.cwiseProduct(rho_).cwiseProduct(y);
  zeta_ *= eps_c;
  k_ *= 2.0 * eps_c;
  if (!finite_outer_products(zeta_, v_, k_, x)) return false;
  // Eq. 11: dC(:, j) = eps_c (zeta v_j - 2 k x_j), dh = -2 eps_c k.
  add_clipped_outer_products(zeta_, v_, k_, x, clip_c, C);
  if (clip_c > 0.0) {
    h -= k_.cwiseMax(-clip_c).cwiseMin(clip_c);
  } else {
    h -= k_;
  }
  return true;
}

double TimeLoopError::flops(int sensors, int motors) {
  const double n = sensors;
  const double m = motors;
  const double jacobian = m * n + 2.0 * n * n * m;  // A diag(g'), then (.) C
  const double gram = n * n * (n + 1.0) + n;        // lower triangle of L L^T, + reg
  const double cholesky = n * n * n / 3.0;          // G D^-1 G^T
  const double solve = 2.0 * n * n;                 // the carried forward solve and the back solve
  const double shift = 2.0 * n + 2.0 * n * n;       // E, v = L^T u
  const double gradient = 2.0 * n * m * 2.0 + 3.0 * m         // zeta = (A G)^T u, rho, k
                          + 2.0 * m + 4.0 * m * n + 2.0 * m;  // scaling, C += dC, h += dh
  return jacobian + gram + cholesky + solve + shift + gradient + 2.0 * m;  // + g'
}

}  // namespace hk::controller
