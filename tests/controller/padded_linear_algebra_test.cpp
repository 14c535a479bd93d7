// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "controller/test_matrices.hpp"
#include "kernels/padded_linear_algebra.hpp"

namespace padded = hk::controller::padded;
using padded::PaddedMatrix;

namespace {

struct Shape {
  int n;
  int m;
};

// Every remainder of n and m modulo the packet width, one packet, several, and the IDL's scale.
const auto kShapes = {Shape{1, 1},   Shape{2, 2},   Shape{3, 5},   Shape{4, 4},  Shape{5, 3},
                      Shape{6, 3},   Shape{7, 9},   Shape{8, 8},   Shape{9, 2},  Shape{12, 12},
                      Shape{13, 11}, Shape{20, 20}, Shape{33, 17}, Shape{64, 64}};

PaddedMatrix padded_copy(const Eigen::MatrixXd& M) {
  PaddedMatrix out(static_cast<int>(M.rows()), static_cast<int>(M.cols()));
  out.assign(M, Eigen::VectorXd::Ones(M.cols()));
  return out;
}

// The padding rows of a padded matrix, which every kernel must leave zero.
double padding_magnitude(const PaddedMatrix& M) {
  double largest = 0.0;
  for (int j = 0; j < M.cols(); ++j) {
    for (int i = M.rows(); i < M.stride(); ++i) largest = std::max(largest, std::abs(M(i, j)));
  }
  return largest;
}

Eigen::MatrixXd lower_of(const PaddedMatrix& M) {
  return M.view().triangularView<Eigen::Lower>().toDenseMatrix();
}

}  // namespace

TEST_CASE("PaddedKernelsAgreeWithEigenAtEverySize", "[padded_linear_algebra]") {
  for (const Shape s : kShapes) {
    INFO("n = " << s.n << ", m = " << s.m);
    std::mt19937_64 rng(77 + s.n * 100 + s.m);
    const Eigen::MatrixXd A = hk::test::near_identity(s.n, s.m, 1.0, 0.4, rng);
    const Eigen::MatrixXd C = hk::test::near_identity(s.m, s.n, 0.8, 0.4, rng);
    const Eigen::VectorXd g = hk::test::uniform_vector(s.m, 0.5, rng).array() + 0.5;
    const Eigen::VectorXd xi = hk::test::uniform_vector(s.n, 1.0, rng);
    const double reg = 1e-3;

    const PaddedMatrix a = padded_copy(A);
    CHECK(a.view() == A);
    PaddedMatrix ag(s.n, s.m);
    ag.assign(A, g);
    CHECK(ag.view() == A * g.asDiagonal());
    CHECK(padding_magnitude(ag) == 0.0);
    PaddedMatrix L(s.n, s.n);
    padded::product(ag, C, L);
    const Eigen::MatrixXd L_eigen = A * g.asDiagonal() * C;
    CHECK(hk::test::relative_max_error(L.view(), L_eigen) < 1e-14);
    CHECK(padding_magnitude(L) == 0.0);

    PaddedMatrix Q(s.n, s.n);
    padded::lower_gram(L, reg, Q);
    const Eigen::MatrixXd Q_eigen =
        L_eigen * L_eigen.transpose() + reg * Eigen::MatrixXd::Identity(s.n, s.n);
    const Eigen::MatrixXd Q_lower = Q_eigen.triangularView<Eigen::Lower>();
    CHECK(hk::test::relative_max_error(lower_of(Q), Q_lower) < 1e-14);
    CHECK(padding_magnitude(Q) == 0.0);

    // G = R diag(R_jj) and d_j = R_jj^2 for Eigen's Cholesky factor R.
    Eigen::VectorXd inverse_pivots(s.n);
    REQUIRE(padded::ldlt_in_place(Q, inverse_pivots));
    const Eigen::LLT<Eigen::MatrixXd> llt(Q_eigen);
    const Eigen::MatrixXd R_eigen = llt.matrixL();
    const Eigen::MatrixXd G_eigen = R_eigen * R_eigen.diagonal().asDiagonal();
    CHECK(hk::test::relative_max_error(lower_of(Q), G_eigen) < 1e-12);
    CHECK(hk::test::relative_max_error(
              inverse_pivots, R_eigen.diagonal().array().square().inverse().matrix()) < 1e-12);
    CHECK(padding_magnitude(Q) == 0.0);

    const Eigen::VectorXd u_eigen = llt.solve(xi);

    // xi carried as a row below Q: the factorisation solves (G D^-1) z = xi on the way, z^T D^-1 z
    // is xi^T Q^-1 xi, and ldlt_back_solve then gives u = Q^-1 xi from z.
    Eigen::MatrixXd Q_and_xi(s.n + 1, s.n);
    Q_and_xi << Q_lower, xi.transpose();
    PaddedMatrix carried = padded_copy(Q_and_xi);
    Eigen::VectorXd carried_inverse(s.n);
    REQUIRE(padded::ldlt_in_place(carried, carried_inverse));
    const Eigen::VectorXd z_eigen =
        R_eigen.diagonal().asDiagonal() * R_eigen.triangularView<Eigen::Lower>().solve(xi);
    const Eigen::VectorXd z = carried.view().row(s.n).transpose();
    CHECK(hk::test::relative_max_error(z, z_eigen) < 1e-10);
    CHECK(z.dot(carried_inverse.cwiseProduct(z)) == Approx(xi.dot(u_eigen)).epsilon(1e-10));
    CHECK(padding_magnitude(carried) == 0.0);
    Eigen::VectorXd u_back = Eigen::VectorXd::Constant(carried.stride(), 7.0);  // junk below n
    u_back.head(s.n) = z;
    padded::ldlt_back_solve(carried, carried_inverse, u_back);
    CHECK(hk::test::relative_max_error(u_back.head(s.n), u_eigen) < 1e-10);
    CHECK(u_back.tail(u_back.size() - s.n).cwiseAbs().sum() == 0.0);
    // The solution solves the system it was asked to: Q u = xi to rounding.
    CHECK(hk::test::relative_max_error(Q_eigen * u_back.head(s.n), xi) < 1e-10);
    // L and a have the square's stride, which is shorter than the carried one when n is a
    // whole number of packets.
    const Eigen::VectorXd u = u_back.head(L.stride());

    Eigen::VectorXd out(s.n);
    padded::transposed_product(L, u, out);
    CHECK(hk::test::relative_max_error(out, L_eigen.transpose() * u.head(s.n)) < 1e-12);
    Eigen::VectorXd out_m(s.m);
    padded::transposed_product(a, u, out_m);
    CHECK(hk::test::relative_max_error(out_m, A.transpose() * u.head(s.n)) < 1e-12);
  }
}

TEST_CASE("PaddedLdltRejectsWhatIsNotPositiveDefinite", "[padded_linear_algebra]") {
  const int n = GENERATE(1, 3, 6, 9);
  INFO("n = " << n);
  Eigen::VectorXd inverse_pivots(n);
  SECTION("singular: a Gram matrix with a zero row, without reg") {
    std::mt19937_64 rng(5);
    Eigen::MatrixXd B = hk::test::uniform_matrix(n, n, 1.0, rng);
    B.row(n - 1).setZero();
    PaddedMatrix L = padded_copy(B);
    PaddedMatrix Q(n, n);
    padded::lower_gram(L, 0.0, Q);
    CHECK_FALSE(padded::ldlt_in_place(Q, inverse_pivots));
  }
  SECTION("indefinite") {
    Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n);
    M(n - 1, n - 1) = -1.0;
    PaddedMatrix Q = padded_copy(M);
    CHECK_FALSE(padded::ldlt_in_place(Q, inverse_pivots));
  }
  SECTION("not finite") {
    Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n);
    M(n - 1, 0) = std::numeric_limits<double>::quiet_NaN();
    PaddedMatrix Q = padded_copy(M);
    CHECK_FALSE(padded::ldlt_in_place(Q, inverse_pivots));
  }
}
