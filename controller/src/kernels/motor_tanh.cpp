// SPDX-License-Identifier: Apache-2.0
#include "kernels/motor_tanh.hpp"

#include <cassert>
#include <cmath>

#include "kernels/padded_linear_algebra.hpp"

namespace hk::controller {

MotorTanh::MotorTanh(int size)
    : twice_z_(Eigen::ArrayXd::Ones(padded::padded_rows(size))),
      work_(Eigen::ArrayXd::Zero(padded::padded_rows(size))) {}

void MotorTanh::apply(const Eigen::VectorXd& z, Eigen::VectorXd& y) {
  const Eigen::Index m = z.size();
  assert(y.size() == m && twice_z_.size() >= m);
  constexpr double kSaturated = 40.0;  // tanh(20) = 1 - 8.5e-18 rounds to 1
  constexpr double kLinear = 1e-9;     // tanh z = z - z^3 / 3 rounds to z below this
  twice_z_.head(m) = (2.0 * z.array()).cwiseMax(-kSaturated).cwiseMin(kSaturated);
  // With u = exp(2z) and p = (u - 1) 2z: e = p / log u, and e / (e + 2) = p / (p + 2 log u).
  work_ = twice_z_.exp();
  work_ = ((work_ - 1.0) * twice_z_) / ((work_ - 1.0) * twice_z_ + 2.0 * work_.log());
  y = work_.head(m).matrix();
  for (Eigen::Index i = 0; i < m; ++i) {
    if (std::abs(z(i)) < kLinear) y(i) = z(i);
  }
}

}  // namespace hk::controller
