// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <limits>

#include "controller/test_matrices.hpp"
#include "hk/controller/forward_model.hpp"

TEST_CASE("ModelErrorIsSensorMinusPrediction", "[forward_model]") {
  std::mt19937_64 rng(3);
  const Eigen::MatrixXd A = hk::test::uniform_matrix(4, 2, 1.0, rng);
  const Eigen::VectorXd b = hk::test::uniform_vector(4, 1.0, rng);
  const Eigen::VectorXd y = hk::test::uniform_vector(2, 1.0, rng);
  const Eigen::VectorXd x = hk::test::uniform_vector(4, 1.0, rng);
  Eigen::VectorXd xi(4);
  hk::controller::model_error(A, b, y, x, xi);
  CHECK(hk::test::relative_max_error(xi, x - A * y - b) < 1e-15);
}

TEST_CASE("ModelStepIsEq12", "[forward_model]") {
  std::mt19937_64 rng(4);
  const Eigen::MatrixXd A = hk::test::uniform_matrix(3, 2, 1.0, rng);
  const Eigen::VectorXd b = hk::test::uniform_vector(3, 1.0, rng);
  const Eigen::VectorXd xi = hk::test::uniform_vector(3, 0.2, rng);
  const Eigen::VectorXd y = hk::test::uniform_vector(2, 1.0, rng);
  Eigen::MatrixXd A_next = A;
  Eigen::VectorXd b_next = b;
  REQUIRE(hk::controller::apply_model_step(xi, y, 0.1, 0.003, 0.0, A_next, b_next));
  CHECK(hk::test::relative_max_error(A_next - A, 0.1 * xi * y.transpose() - 0.003 * A) < 1e-12);
  CHECK(hk::test::relative_max_error(b_next - b, 0.1 * xi - 0.003 * b) < 1e-12);

  // Clipped: every element of dA, db bounded by clip_a.
  A_next = A;
  b_next = b;
  REQUIRE(hk::controller::apply_model_step(xi, y, 0.1, 0.003, 0.004, A_next, b_next));
  const Eigen::MatrixXd dA =
      (0.1 * xi * y.transpose() - 0.003 * A).cwiseMax(-0.004).cwiseMin(0.004);
  CHECK(hk::test::relative_max_error(A_next - A, dA) < 1e-12);
  CHECK((b_next - b).cwiseAbs().maxCoeff() <= 0.004 + 1e-16);
}

TEST_CASE("NonFiniteModelErrorChangesNothing", "[forward_model]") {
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(2);
  const Eigen::Vector2d xi(std::numeric_limits<double>::infinity(), 0.0);
  CHECK_FALSE(hk::controller::apply_model_step(xi, Eigen::Vector2d(0.5, 0.5), 0.1, 0.0, 0.0, A, b));
  CHECK(A == Eigen::MatrixXd::Identity(2, 2));
  CHECK(b.isZero(0.0));
}

TEST_CASE("ModelStepDescendsThePredictionError", "[forward_model]") {
  // Without damping, Eq. 12 is gradient descent on |xi|^2 / 2: the model's error on the same
  // sample shrinks after one step.
  std::mt19937_64 rng(5);
  Eigen::MatrixXd A = hk::test::uniform_matrix(3, 3, 1.0, rng);
  Eigen::VectorXd b = hk::test::uniform_vector(3, 1.0, rng);
  const Eigen::VectorXd y = hk::test::uniform_vector(3, 1.0, rng);
  const Eigen::VectorXd x = hk::test::uniform_vector(3, 1.0, rng);
  Eigen::VectorXd xi(3);
  hk::controller::model_error(A, b, y, x, xi);
  const double before = xi.norm();
  REQUIRE(hk::controller::apply_model_step(xi, y, 0.1, 0.0, 0.0, A, b));
  hk::controller::model_error(A, b, y, x, xi);
  CHECK(xi.norm() < before);
}
