// SPDX-License-Identifier: Apache-2.0
#pragma once
// Dense kernels of the time-loop error (TimeLoopError) for the sizes of a robot (n, m from 1 to
// the IDL bounds), written for small matrices, where a general GEMM spends its time packing and
// dispatching and a Cholesky factorisation waits on its square roots. Every matrix here is
// column-major with its columns padded to a multiple of kLanes rows (row_packets.hpp),
// and the padding rows are kept zero, so each column is whole packets: no scalar tails and one
// code path for every n. The packets are Eigen fixed-size vectors, so they compile to SSE2 by
// default and to AVX or AVX-512 with -march=native; the products keep register blocks sized to
// the register file.
//
// Results agree with the straightforward Eigen expressions to rounding (tested at every
// remainder of n modulo the packet width). None of them allocates or throws; preconditions
// (shapes) are checked with assertions only.

#include <Eigen/Core>

#include "kernels/row_packets.hpp"

namespace hk::controller::padded {

using hk::controller::kLanes;  // row_packets.hpp: the one packet width of the kernels

// Rows rounded up to whole packets.
inline int padded_rows(int rows) { return (rows + kLanes - 1) / kLanes * kLanes; }

// A rows x cols matrix stored as padded_rows(max(rows, stride_rows)) x cols, padding zero.
// Kernels that combine matrices need equal strides; stride_rows lets a matrix share the stride
// of a taller one.
class PaddedMatrix {
 public:
  PaddedMatrix(int rows, int cols, int stride_rows = 0);

  int rows() const { return rows_; }
  int cols() const { return static_cast<int>(storage_.cols()); }
  int stride() const { return static_cast<int>(storage_.rows()); }
  double* col(int j) { return storage_.data() + static_cast<Eigen::Index>(j) * stride(); }
  const double* col(int j) const {
    return storage_.data() + static_cast<Eigen::Index>(j) * stride();
  }
  double& operator()(int i, int j) { return storage_(i, j); }
  double operator()(int i, int j) const { return storage_(i, j); }
  // The rows x cols matrix (without the padding).
  Eigen::Block<const Eigen::MatrixXd> view() const { return storage_.topRows(rows_); }

  // Copies M diag(column_scale) in (column j times column_scale(j)); the padding stays zero.
  void assign(const Eigen::MatrixXd& M, const Eigen::VectorXd& column_scale);

 private:
  int rows_;
  Eigen::MatrixXd storage_;
};

// A vector of n entries stored as padded_rows(n), padding zero: the solution of the back solve.
using PaddedVector = Eigen::VectorXd;

// D = P W: P is n x k (padded), W is k x c (plain column-major), D is n x c (padded).
void product(const PaddedMatrix& P, const Eigen::MatrixXd& W, PaddedMatrix& D);

// The lower triangle (diagonal included) of Q = L L^T + reg I; L is n x k, Q is n x n or
// taller (rows below n are set to zero), with L's stride. Entries above the diagonal inside the
// kLanes x kLanes diagonal blocks are scratch; the others are not written.
void lower_gram(const PaddedMatrix& L, double reg, PaddedMatrix& Q);

// Cholesky factorisation without square roots, Q = G D^-1 G^T (G lower with diag(G) = D, the
// pivots; G D^-1/2 is the Cholesky factor), in place, left-looking, column by column, on the
// top n x n of Q (n = Q.cols()): its lower triangle becomes G and inverse_pivots (n entries)
// holds 1 / d_j. Only a division per column lies on the critical path. Reads only the lower
// triangle. Rows below the square ride along: such a row q^T becomes z^T with
// (G D^-1) z = q, the forward solve of a right-hand side stored there, at no extra cost while
// the row lies in the padding; then q^T Q^-1 q = sum_j z_j^2 / d_j. Returns false when Q is
// not positive definite to working precision (a pivot not finite, or at most 4 n epsilon
// times its diagonal entry: a rank-deficient L L^T leaves pivots of rounding size, not zero);
// Q is then partly overwritten.
bool ldlt_in_place(PaddedMatrix& Q, Eigen::VectorXd& inverse_pivots);

// Turns z (from a carried row of ldlt_in_place) into u = Q^-1 q by solving D^-1 G^T u = z in
// place: u is a padded vector (G.stride() entries) holding z on entry; its padding is zeroed.
void ldlt_back_solve(const PaddedMatrix& G, const Eigen::VectorXd& inverse_pivots, PaddedVector& u);

// out = M^T u: M is n x k (padded), u a padded vector of n, out has k entries.
void transposed_product(const PaddedMatrix& M, const PaddedVector& u, Eigen::VectorXd& out);

}  // namespace hk::controller::padded
