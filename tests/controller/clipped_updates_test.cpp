// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include "controller/test_matrices.hpp"
#include "hk/controller/clipped_updates.hpp"

namespace {

Eigen::MatrixXd clipped(const Eigen::MatrixXd& D, double clip) {
  return clip > 0.0 ? Eigen::MatrixXd(D.cwiseMax(-clip).cwiseMin(clip)) : D;
}

}  // namespace

TEST_CASE("ClippedUpdatesEqualTheirFormulas", "[clipped_updates]") {
  // Every remainder of the row count modulo the packet width of four, with and without clipping.
  const int rows = GENERATE(1, 2, 3, 4, 5, 7, 8, 9, 20, 23);
  const int cols = GENERATE(1, 3, 20);
  const double clip = GENERATE(0.0, 0.05);
  INFO("rows = " << rows << ", cols = " << cols << ", clip = " << clip);
  std::mt19937_64 rng(11 + rows * 31 + cols);
  const Eigen::MatrixXd M0 = hk::test::uniform_matrix(rows, cols, 1.0, rng);
  const Eigen::VectorXd a = hk::test::uniform_vector(rows, 0.3, rng);
  const Eigen::VectorXd b = hk::test::uniform_vector(rows, 0.3, rng);
  const Eigen::VectorXd v = hk::test::uniform_vector(cols, 0.5, rng);
  const Eigen::VectorXd x = hk::test::uniform_vector(cols, 0.5, rng);

  Eigen::MatrixXd M = M0;
  hk::controller::add_clipped_outer_products(a, v, b, x, clip, M);
  const Eigen::MatrixXd expected = M0 + clipped(a * v.transpose() - b * x.transpose(), clip);
  CHECK(hk::test::relative_max_error(M, expected) < 1e-15);
  if (clip > 0.0) CHECK((M - M0).cwiseAbs().maxCoeff() <= clip * (1.0 + 1e-12));

  M = M0;
  const double eps = 0.7;
  const double beta = 0.01;
  hk::controller::add_clipped_decayed_outer_product(a, v, eps, beta, clip, M);
  const Eigen::MatrixXd expected_decay = M0 + clipped(eps * a * v.transpose() - beta * M0, clip);
  CHECK(hk::test::relative_max_error(M, expected_decay) < 1e-15);
  if (clip > 0.0) CHECK((M - M0).cwiseAbs().maxCoeff() <= clip * (1.0 + 1e-12));
}
