#include "hk/controller/clipped_updates.hpp"

#include <algorithm>
#include <cassert>
#include <limits>

namespace hk::controller {
namespace {

using Four = Eigen::Matrix<double, 4, 1>;

Four load(const double* p) { return Eigen::Map<const Four>(p); }
void store(double* p, const Four& v) {
  Eigen::Map<Four> target(p);
  target = v;
}

// Clipping to +-infinity changes nothing, so one code path serves clip = 0.
double clip_bound(double clip) {
  return clip > 0.0 ? clip : std::numeric_limits<double>::infinity();
}

}  // namespace

void add_clipped_outer_products(const Eigen::VectorXd& a, const Eigen::VectorXd& v,
                                const Eigen::VectorXd& b, const Eigen::VectorXd& x, double clip,
                                Eigen::MatrixXd& M) {
  const Eigen::Index rows = M.rows();
  assert(a.size() == rows && b.size() == rows && v.size() == M.cols() && x.size() == M.cols());
  const double bound = clip_bound(clip);
  const Four upper = Four::Constant(bound);
  const Four lower = Four::Constant(-bound);
  const Eigen::Index whole = rows / 4 * 4;
  for (Eigen::Index j = 0; j < M.cols(); ++j) {
    double* m = M.col(j).data();
    const double vj = v(j);
    const double xj = x(j);
    for (Eigen::Index i = 0; i < whole; i += 4) {
      const Four d = load(a.data() + i) * vj - load(b.data() + i) * xj;
      store(m + i, load(m + i) + d.cwiseMax(lower).cwiseMin(upper));
    }
    for (Eigen::Index i = whole; i < rows; ++i) {
      m[i] += std::min(std::max(a(i) * vj - b(i) * xj, -bound), bound);
    }
  }
}

void add_clipped_decayed_outer_product(const Eigen::VectorXd& xi, const Eigen::VectorXd& y,
                                       double eps, double beta, double clip, Eigen::MatrixXd& M) {
  const Eigen::Index rows = M.rows();
  assert(xi.size() == rows && y.size() == M.cols());
  const double bound = clip_bound(clip);
  const Four upper = Four::Constant(bound);
  const Four lower = Four::Constant(-bound);
  const Eigen::Index whole = rows / 4 * 4;
  for (Eigen::Index j = 0; j < M.cols(); ++j) {
    double* m = M.col(j).data();
    const double sj = eps * y(j);
    for (Eigen::Index i = 0; i < whole; i += 4) {
      const Four old = load(m + i);
      const Four d = load(xi.data() + i) * sj - old * beta;
      store(m + i, old + d.cwiseMax(lower).cwiseMin(upper));
    }
    for (Eigen::Index i = whole; i < rows; ++i) {
      m[i] += std::min(std::max(xi(i) * sj - m[i] * beta, -bound), bound);
    }
  }
}

}  // namespace hk::controller
