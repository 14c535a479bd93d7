// SPDX-License-Identifier: Apache-2.0
#pragma once
// y = M x for the step's small plain column-major matrices (z = C x of Eq. 2, A y of Eq. 3,
// rho = C v of Eq. 11): rows in packets of kLanes, then single rows, each packet summed over
// the columns in two interleaved sums (even and odd columns) held in registers. Agrees with
// Eigen's product to rounding (tested). M is r x c, x has c entries, y has r; y must not be x.
// No allocation, no throw.

#include <Eigen/Core>

namespace hk::controller {

void multiply(const Eigen::MatrixXd& M, const Eigen::Ref<const Eigen::VectorXd>& x,
              Eigen::VectorXd& y);

}  // namespace hk::controller
