// SPDX-License-Identifier: Apache-2.0
#pragma once
// The controller's output function g(z) = tanh(z) (Eq. 2) for a whole motor vector at once, on
// Eigen's vectorised exp and log instead of one libm call per motor:
//
//   tanh z = e / (e + 2),  e = expm1(2 z) = (u - 1) 2z / log u,  u = exp(2 z)   (Kahan's expm1)
//          = p / (p + 2 log u),  p = (u - 1) 2z                                 (one division)
//
// Within 10 ulp of std::tanh (tested); 2z is clamped to [-40, 40] (tanh rounds to +-1 there)
// and |z| < 1e-9 gives z (tanh z = z to rounding there). The work buffers are padded to whole
// packets, so no entry falls back to the scalar exp.

#include <Eigen/Core>

namespace hk::controller {

class MotorTanh {
 public:
  explicit MotorTanh(int size);

  // y = tanh(z), entry by entry; z and y have `size` entries, z finite. No allocation.
  void apply(const Eigen::VectorXd& z, Eigen::VectorXd& y);

 private:
  Eigen::ArrayXd twice_z_;  // 2z clamped, padded with ones
  Eigen::ArrayXd work_;
};

}  // namespace hk::controller
