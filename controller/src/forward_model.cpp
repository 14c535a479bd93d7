// SPDX-License-Identifier: Apache-2.0
#include "hk/controller/forward_model.hpp"

#include "hk/controller/clipped_updates.hpp"
#include "kernels/matrix_vector.hpp"

namespace hk::controller {

void model_error(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& y,
                 const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd& xi) {
  multiply(A, y, xi);
  xi = x - b - xi;
}

bool apply_model_step(const Eigen::VectorXd& xi, const Eigen::VectorXd& y, double eps_a,
                      double damping, double clip_a, Eigen::MatrixXd& A, Eigen::VectorXd& b) {
  constexpr double kLimit = 1e150;  // |eps_a xi_i y_j| stays far from overflow below this
  // NaN and infinity fail the comparison too: one pass instead of allFinite() and a maximum.
  if (!(eps_a * xi.cwiseAbs().maxCoeff<Eigen::PropagateNaN>() < kLimit)) return false;
  // Eq. 12: dA(:, j) = eps_a xi y_j - damping A(:, j), db = eps_a xi - damping b.
  add_clipped_decayed_outer_product(xi, y, eps_a, damping, clip_a, A);
  if (clip_a > 0.0) {
    b += (eps_a * xi - damping * b).cwiseMax(-clip_a).cwiseMin(clip_a);
  } else {
    b += eps_a * xi - damping * b;
  }
  return true;
}

double model_flops(int sensors, int motors) {
  const double n = sensors;
  const double m = motors;
  return 2.0 * n * m + 2.0 * n  // xi
         + n + 4.0 * n * m      // A += dA
         + 4.0 * n;             // b += db
}

}  // namespace hk::controller
