// SPDX-License-Identifier: Apache-2.0
#include "hk/controller/clipped_updates.hpp"

#include "kernels/row_packets.hpp"

#include <algorithm>
#include <cassert>
#include <limits>

namespace hk::controller {
namespace {

// Clipping to +-infinity changes nothing, so one code path serves clip = 0.
double clip_bound(double clip) {
  return clip > 0.0 ? clip : std::numeric_limits<double>::infinity();
}

}  // namespace

void add_clipped_outer_products(const Eigen::VectorXd& a, const Eigen::VectorXd& v,
                                const Eigen::VectorXd& b, const Eigen::VectorXd& x, double clip,
                                Eigen::MatrixXd& M) {
  assert(a.size() == M.rows() && b.size() == M.rows() && v.size() == M.cols() &&
         x.size() == M.cols());
  const double bound = clip_bound(clip);
  for (Eigen::Index j = 0; j < M.cols(); ++j) {
    double* m = M.col(j).data();
    const double vj = v(j);
    const double xj = x(j);
    for_row_packets(M.rows(), [&](auto width, Eigen::Index i) {
      constexpr int W = decltype(width)::value;
      const Packet<W> d = load<W>(a.data() + i) * vj - load<W>(b.data() + i) * xj;
      store<W>(m + i, load<W>(m + i) + d.cwiseMax(-bound).cwiseMin(bound));
    });
  }
}

void add_clipped_decayed_outer_product(const Eigen::VectorXd& xi, const Eigen::VectorXd& y,
                                       double eps, double beta, double clip, Eigen::MatrixXd& M) {
  assert(xi.size() == M.rows() && y.size() == M.cols());
  const double bound = clip_bound(clip);
  for (Eigen::Index j = 0; j < M.cols(); ++j) {
    double* m = M.col(j).data();
    const double sj = eps * y(j);
    for_row_packets(M.rows(), [&](auto width, Eigen::Index i) {
      constexpr int W = decltype(width)::value;
      const Packet<W> old = load<W>(m + i);
      const Packet<W> d = load<W>(xi.data() + i) * sj - old * beta;
      store<W>(m + i, old + d.cwiseMax(-bound).cwiseMin(bound));
    });
  }
}

}  // namespace hk::controller
