// SPDX-License-Identifier: Apache-2.0
#pragma once
// The kernels' one packet width (internal to hk_controller): kLanes doubles, an Eigen
// fixed-size vector that compiles to SIMD registers of whatever width the build has. Padded
// matrices (padded_linear_algebra.hpp) are whole packets per column; plain Eigen matrices are
// walked in packets with single-row tails (for_row_packets).

#include <type_traits>

#include <Eigen/Core>

namespace hk::controller {

// Doubles per packet: one AVX-512 register when the build has it (-march=native on such a
// machine), else four (one AVX register, or two SSE2 registers).
#ifdef EIGEN_VECTORIZE_AVX512
constexpr int kLanes = 8;
#else
constexpr int kLanes = 4;
#endif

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

// Calls op(width, i) over rows [0, rows): packets of kLanes, then at most one each of
// kLanes / 2, kLanes / 4, ..., 1 rows for the tail; width is an std::integral_constant.
template <int Width = kLanes, typename Op>
void for_row_packets(Eigen::Index rows, const Op& op, Eigen::Index i = 0) {
  if constexpr (Width == kLanes) {
    for (; i + kLanes <= rows; i += kLanes) op(std::integral_constant<int, kLanes>{}, i);
  } else if (i + Width <= rows) {
    op(std::integral_constant<int, Width>{}, i);
    i += Width;
  }
  if constexpr (Width > 1) for_row_packets<Width / 2>(rows, op, i);
}

}  // namespace hk::controller
