#include <catch2/catch.hpp>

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
  Eigen::MatrixXd dA(3, 2);
  Eigen::VectorXd db(3);
  hk::controller::model_step(A, b, xi, y, 0.1, 0.003, dA, db);
  CHECK(hk::test::relative_max_error(dA, 0.1 * xi * y.transpose() - 0.003 * A) < 1e-14);
  CHECK(hk::test::relative_max_error(db, 0.1 * xi - 0.003 * b) < 1e-14);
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
  Eigen::MatrixXd dA(3, 3);
  Eigen::VectorXd db(3);
  hk::controller::model_error(A, b, y, x, xi);
  const double before = xi.norm();
  hk::controller::model_step(A, b, xi, y, 0.1, 0.0, dA, db);
  A += dA;
  b += db;
  hk::controller::model_error(A, b, y, x, xi);
  CHECK(xi.norm() < before);
}
