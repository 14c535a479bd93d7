// SPDX-License-Identifier: Apache-2.0
#pragma once
// The two learning updates of the step as single passes over a plain column-major matrix,
// eight rows at a time, then four, then single rows, and every element
// clipped to [-clip, clip] before it is added (clip = 0: no clipping):
//
//   Eq. 11   M += clip(a v^T - b x^T)      (dC = eps_c (zeta v^T - 2 k x^T), a and b scaled)
//   Eq. 12   M += clip(xi (eps y)^T - beta M)   (dA = eps_a xi y^T - damping A)
//
// Shapes: M is r x c; a, b, xi have r entries; v, x, y have c. No allocation, no throw; the
// caller checks finiteness first.

#include <Eigen/Core>

namespace hk::controller {

void add_clipped_outer_products(const Eigen::VectorXd& a, const Eigen::VectorXd& v,
                                const Eigen::VectorXd& b, const Eigen::VectorXd& x, double clip,
                                Eigen::MatrixXd& M);

void add_clipped_decayed_outer_product(const Eigen::VectorXd& xi, const Eigen::VectorXd& y,
                                       double eps, double beta, double clip, Eigen::MatrixXd& M);

}  // namespace hk::controller
