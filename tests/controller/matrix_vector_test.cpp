// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include "controller/test_matrices.hpp"
#include "kernels/matrix_vector.hpp"

TEST_CASE("MultiplyAgreesWithEigenAtEveryRemainder", "[matrix_vector]") {
  const int rows = GENERATE(1, 2, 3, 4, 5, 7, 8, 9, 12, 13, 20, 23, 64);
  const int cols = GENERATE(1, 2, 3, 6, 20, 33);
  INFO("rows = " << rows << ", cols = " << cols);
  std::mt19937_64 rng(5 + rows * 100 + cols);
  const Eigen::MatrixXd M = hk::test::uniform_matrix(rows, cols, 1.0, rng);
  const Eigen::VectorXd x = hk::test::uniform_vector(cols, 1.0, rng);
  Eigen::VectorXd y = Eigen::VectorXd::Constant(rows, 99.0);
  hk::controller::multiply(M, x, y);
  const Eigen::VectorXd expected = M * x;
  CHECK((y - expected).cwiseAbs().maxCoeff() <= 1e-14 * (M.cwiseAbs() * x.cwiseAbs()).maxCoeff());
}
