#include "hk/controller/time_loop_error.hpp"

#include <limits>

namespace hk::controller {
namespace {

// Whether a v^T - b x^T is finite in every element: all four vectors finite and no product
// large enough to overflow. Cheaper than checking the m x n result.
bool finite_outer_products(const Eigen::VectorXd& a, const Eigen::VectorXd& v,
                           const Eigen::VectorXd& b, const Eigen::VectorXd& x) {
  constexpr double kLimit = 1e150;  // kLimit^2 < max double / 2
  const auto bounded = [](const Eigen::VectorXd& w) {
    return w.allFinite() && w.cwiseAbs().maxCoeff() < kLimit;
  };
  return bounded(a) && bounded(v) && bounded(b) && bounded(x);
}

}  // namespace

TimeLoopError::TimeLoopError(int sensors, int motors)
    : g_prime_(Eigen::VectorXd::Zero(motors)),
      a_(sensors, motors),
      l_(sensors, sensors),
      q_(sensors, sensors),
      inverse_diagonal_(Eigen::VectorXd::Ones(sensors)),
      u_(Eigen::VectorXd::Zero(padded::padded_rows(sensors))),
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
  if (!padded::cholesky_in_place(q_, inverse_diagonal_)) {
    error_ = std::numeric_limits<double>::infinity();
    return false;
  }
  u_.head(n) = xi;
  padded::cholesky_solve(q_, inverse_diagonal_, u_, u_);
  error_ = xi.dot(u_.head(n));  // Eq. 8
  padded::transposed_product(l_, u_, v_);
  return true;
}

bool TimeLoopError::apply_controller_step(const Eigen::VectorXd& x, const Eigen::VectorXd& y,
                                          double eps_c, double clip_c, Eigen::MatrixXd& C,
                                          Eigen::VectorXd& h) {
  padded::transposed_product(a_, u_, zeta_);  // zeta = diag(g') A^T u = g' .* mu
  rho_.noalias() = C * v_;
  k_ = zeta_.cwiseProduct(rho_).cwiseProduct(y);
  zeta_ *= eps_c;
  k_ *= 2.0 * eps_c;
  if (!finite_outer_products(zeta_, v_, k_, x)) return false;
  // Eq. 11, column by column: dC(:, j) = eps_c (zeta v_j - 2 k x_j), dh = -2 eps_c k.
  if (clip_c > 0.0) {
    for (Eigen::Index j = 0; j < C.cols(); ++j) {
      C.col(j) += (v_(j) * zeta_ - x(j) * k_).cwiseMax(-clip_c).cwiseMin(clip_c);
    }
    h -= k_.cwiseMax(-clip_c).cwiseMin(clip_c);
  } else {
    for (Eigen::Index j = 0; j < C.cols(); ++j) C.col(j) += v_(j) * zeta_ - x(j) * k_;
    h -= k_;
  }
  return true;
}

double TimeLoopError::flops(int sensors, int motors) {
  const double n = sensors;
  const double m = motors;
  const double jacobian = m * n + 2.0 * n * n * m;  // diag(g') C, then A (.)
  const double gram = n * n * (n + 1.0) + n;        // lower triangle of L L^T, + reg
  const double cholesky = n * n * n / 3.0;
  const double solve = 2.0 * n * n;
  const double shift = 2.0 * n + 2.0 * n * n;                 // E, v = L^T u
  const double gradient = 2.0 * n * m * 2.0 + 3.0 * m         // mu, rho, zeta, k
                          + 2.0 * m + 4.0 * m * n + 2.0 * m;  // scaling, C += dC, h += dh
  return jacobian + gram + cholesky + solve + shift + gradient + 2.0 * m;  // + g'
}

}  // namespace hk::controller
