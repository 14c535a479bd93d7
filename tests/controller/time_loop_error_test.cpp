// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <Eigen/LU>

#include "controller/test_matrices.hpp"
#include "time_loop_error.hpp"

using hk::controller::TimeLoopError;

namespace {

// E(C, h) written out independently of TimeLoopError (Eq. 1, 2, 8): y = tanh(C x + h),
// L = A diag(1 - y^2) C, E = xi^T (L L^T + reg I)^-1 xi, solved by full-pivot LU.
double time_loop_error(const Eigen::MatrixXd& C, const Eigen::VectorXd& h, const Eigen::MatrixXd& A,
                       const Eigen::VectorXd& x, const Eigen::VectorXd& xi, double reg) {
  const Eigen::VectorXd y = (C * x + h).array().tanh();
  const Eigen::VectorXd g_prime = 1.0 - y.array().square();
  const Eigen::MatrixXd L = A * g_prime.asDiagonal() * C;
  const Eigen::MatrixXd Q = L * L.transpose() + reg * Eigen::MatrixXd::Identity(L.rows(), L.rows());
  return xi.dot(Q.fullPivLu().solve(xi));
}

struct Case {
  int n;
  int m;
  double reg;
};

}  // namespace

TEST_CASE("GradientMatchesFiniteDifferences", "[time_loop_error]") {
  // Eq. 11 must be -eps_c/2 times the gradient of E(C, h), by central differences.
  const Case c = GENERATE(Case{2, 2, 0.0}, Case{3, 3, 0.0}, Case{6, 3, 0.05});
  INFO("n = " << c.n << ", m = " << c.m << ", reg = " << c.reg);
  std::mt19937_64 rng(1234 + c.n * 10 + c.m);
  const Eigen::MatrixXd C = hk::test::near_identity(c.m, c.n, 0.8, 0.3, rng);
  const Eigen::VectorXd h = hk::test::uniform_vector(c.m, 0.2, rng);
  const Eigen::MatrixXd A = hk::test::near_identity(c.n, c.m, 1.0, 0.3, rng);
  const Eigen::VectorXd x = hk::test::uniform_vector(c.n, 0.6, rng);
  const Eigen::VectorXd xi = hk::test::uniform_vector(c.n, 0.1, rng);
  const double eps_c = 0.1;

  TimeLoopError tle(c.n, c.m);
  const Eigen::VectorXd y = (C * x + h).array().tanh();
  REQUIRE(tle.evaluate(C, A, y, xi, c.reg));
  CHECK(tle.error() == Approx(time_loop_error(C, h, A, x, xi, c.reg)).epsilon(1e-10));
  Eigen::MatrixXd C_next = C;
  Eigen::VectorXd h_next = h;
  REQUIRE(tle.apply_controller_step(x, y, eps_c, 0.0, C_next, h_next));
  const Eigen::MatrixXd dC = C_next - C;
  const Eigen::VectorXd dh = h_next - h;

  const double step = 1e-6;
  Eigen::MatrixXd grad_C(c.m, c.n);
  for (int i = 0; i < c.m; ++i) {
    for (int j = 0; j < c.n; ++j) {
      Eigen::MatrixXd plus = C, minus = C;
      plus(i, j) += step;
      minus(i, j) -= step;
      grad_C(i, j) =
          (time_loop_error(plus, h, A, x, xi, c.reg) - time_loop_error(minus, h, A, x, xi, c.reg)) /
          (2 * step);
    }
  }
  Eigen::VectorXd grad_h(c.m);
  for (int i = 0; i < c.m; ++i) {
    Eigen::VectorXd plus = h, minus = h;
    plus(i) += step;
    minus(i) -= step;
    grad_h(i) =
        (time_loop_error(C, plus, A, x, xi, c.reg) - time_loop_error(C, minus, A, x, xi, c.reg)) /
        (2 * step);
  }
  CHECK(hk::test::relative_max_error(dC, -eps_c / 2 * grad_C) < 1e-5);
  CHECK(hk::test::relative_max_error(dh, -eps_c / 2 * grad_h) < 1e-5);
  // Descending: a small step along (dC, dh) lowers E.
  const double before = time_loop_error(C, h, A, x, xi, c.reg);
  const double after = time_loop_error(C + 0.01 * dC, h + 0.01 * dh, A, x, xi, c.reg);
  CHECK(after < before);
}

TEST_CASE("ErrorIsTheSquaredInputShiftWithoutRegularisation", "[time_loop_error]") {
  // Eq. 7, 8: with reg = 0 and L invertible, E = v^T v where v = L^-1 xi.
  std::mt19937_64 rng(7);
  const Eigen::MatrixXd C = hk::test::near_identity(3, 3, 1.0, 0.2, rng);
  const Eigen::MatrixXd A = hk::test::near_identity(3, 3, 1.0, 0.2, rng);
  const Eigen::VectorXd y = hk::test::uniform_vector(3, 0.5, rng);
  const Eigen::VectorXd xi = hk::test::uniform_vector(3, 0.1, rng);
  TimeLoopError tle(3, 3);
  REQUIRE(tle.evaluate(C, A, y, xi, 0.0));
  const Eigen::VectorXd g_prime = 1.0 - y.array().square();
  const Eigen::MatrixXd L = A * g_prime.asDiagonal() * C;
  const Eigen::VectorXd v = L.fullPivLu().solve(xi);
  CHECK(tle.error() == Approx(v.squaredNorm()).epsilon(1e-10));
  CHECK(hk::test::relative_max_error(tle.input_shift(), v) < 1e-10);
}

TEST_CASE("ControllerStepIsClippedElementwise", "[time_loop_error]") {
  std::mt19937_64 rng(9);
  const Eigen::MatrixXd C = hk::test::near_identity(3, 3, 1.0, 0.3, rng);
  const Eigen::MatrixXd A = hk::test::near_identity(3, 3, 1.0, 0.3, rng);
  const Eigen::VectorXd x = hk::test::uniform_vector(3, 0.8, rng);
  const Eigen::VectorXd y = (C * x).array().tanh();
  const Eigen::VectorXd xi = hk::test::uniform_vector(3, 0.3, rng);
  TimeLoopError tle(3, 3);
  REQUIRE(tle.evaluate(C, A, y, xi, 0.0));
  Eigen::MatrixXd free_C = C, clipped_C = C;
  Eigen::VectorXd free_h = Eigen::VectorXd::Zero(3), clipped_h = free_h;
  REQUIRE(tle.apply_controller_step(x, y, 1.0, 0.0, free_C, free_h));
  REQUIRE(tle.evaluate(C, A, y, xi, 0.0));
  const double bound = 0.5 * (free_C - C).cwiseAbs().maxCoeff();
  REQUIRE(tle.apply_controller_step(x, y, 1.0, bound, clipped_C, clipped_h));
  const Eigen::MatrixXd expected = (free_C - C).cwiseMax(-bound).cwiseMin(bound);
  CHECK(hk::test::relative_max_error(clipped_C - C, expected) < 1e-12);
  CHECK((clipped_h).cwiseAbs().maxCoeff() <= bound);
}

TEST_CASE("SingularJacobianWithoutRegularisationIsReported", "[time_loop_error]") {
  // n = 6 sensors, m = 3 motors: L L^T has rank 3, so E is undefined without reg.
  std::mt19937_64 rng(8);
  const Eigen::MatrixXd C = hk::test::uniform_matrix(3, 6, 0.5, rng);
  const Eigen::MatrixXd A = hk::test::uniform_matrix(6, 3, 0.5, rng);
  const Eigen::VectorXd y = hk::test::uniform_vector(3, 0.5, rng);
  const Eigen::VectorXd xi = hk::test::uniform_vector(6, 0.1, rng);
  TimeLoopError tle(6, 3);
  CHECK_FALSE(tle.evaluate(C, A, y, xi, 0.0));
  CHECK(std::isinf(tle.error()));
  CHECK(tle.evaluate(C, A, y, xi, 1e-3));
  CHECK(std::isfinite(tle.error()));
}
