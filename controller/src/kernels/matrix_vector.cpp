// SPDX-License-Identifier: Apache-2.0
#include "kernels/matrix_vector.hpp"

#include <cassert>

#include "kernels/row_packets.hpp"

namespace hk::controller {

void multiply(const Eigen::MatrixXd& M, const Eigen::Ref<const Eigen::VectorXd>& x,
              Eigen::VectorXd& y) {
  const Eigen::Index rows = M.rows();
  const Eigen::Index cols = M.cols();
  assert(x.size() == cols && y.size() == rows);
  const double* m = M.data();
  for_row_packets(rows, [&](auto width, Eigen::Index i) {
    constexpr int W = decltype(width)::value;
    Packet<W> even = Packet<W>::Zero();
    Packet<W> odd = Packet<W>::Zero();
    Eigen::Index j = 0;
    for (; j + 1 < cols; j += 2) {
      even += load<W>(m + j * rows + i) * x(j);
      odd += load<W>(m + (j + 1) * rows + i) * x(j + 1);
    }
    if (j < cols) even += load<W>(m + j * rows + i) * x(j);
    store<W>(y.data() + i, even + odd);
  });
}

}  // namespace hk::controller
