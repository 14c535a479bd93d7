// SPDX-License-Identifier: Apache-2.0
#pragma once
// The forward model x_{t+1} = A y_t + b + xi (Eq. 3 with a linear F, Sec. 3.1) and its
// supervised learning rule (Eq. 12, with a bias b learnt the same way):
//
//   xi = x_t - (A y_{t-1} + b)
//   dA = eps_a xi y_{t-1}^T - damping A,   db = eps_a xi - damping b               (Eq. 12)
//
// y_{t-1} is the motor vector actually sent (noise included). A is n x m, b and xi have n
// entries, y has m. Free functions on caller-owned matrices: no allocation, no throw.

#include <Eigen/Core>

namespace hk::controller {

// xi = x - (A y + b): the model error of Eq. 3.
void model_error(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& y,
                 const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd& xi);

// Eq. 12 applied in place: A += clip(dA), b += clip(db), each element clipped to
// [-clip_a, clip_a] (clip_a = 0: no clipping). Returns false, changing nothing, when the update
// would not be finite. One pass over A.
bool apply_model_step(const Eigen::VectorXd& xi, const Eigen::VectorXd& y, double eps_a,
                      double damping, double clip_a, Eigen::MatrixXd& A, Eigen::VectorXd& b);

// Floating-point operations of model_error() + apply_model_step().
double model_flops(int sensors, int motors);

}  // namespace hk::controller
