// SPDX-License-Identifier: Apache-2.0
#pragma once
// Fixed-width packets of doubles over a column (internal to hk_controller): Eigen fixed-size
// vectors, so they compile to SIMD registers of whatever width the build has.

#include <type_traits>

#include <Eigen/Core>

namespace hk::controller {

template <int Width>
using Packet = Eigen::Matrix<double, Width, 1>;

template <int Width>
Packet<Width> load(const double* p) {
  return Eigen::Map<const Packet<Width>>(p);
}

template <int Width>
void store(double* p, const Packet<Width>& v) {
  Eigen::Map<Packet<Width>> target(p);
  target = v;
}

// Calls op(width, i) over rows [0, rows) in packets of 8, then one of 4, then single rows
// (8 doubles are one AVX-512 register, two AVX or four SSE2 ones); width is an
// std::integral_constant.
template <typename Op>
void for_row_packets(Eigen::Index rows, const Op& op) {
  Eigen::Index i = 0;
  for (; i + 8 <= rows; i += 8) op(std::integral_constant<int, 8>{}, i);
  if (i + 4 <= rows) {
    op(std::integral_constant<int, 4>{}, i);
    i += 4;
  }
  for (; i < rows; ++i) op(std::integral_constant<int, 1>{}, i);
}

}  // namespace hk::controller
