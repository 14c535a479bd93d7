// SPDX-License-Identifier: Apache-2.0
#include "kernels/padded_linear_algebra.hpp"

#include "kernels/row_packets.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace hk::controller::padded {
namespace {

using Lanes = Packet<kLanes>;

Lanes load(const double* p) { return hk::controller::load<kLanes>(p); }
void store(double* p, const Lanes& v) { hk::controller::store<kLanes>(p, v); }

// Blocks of up to kBlockPackets packets by kBlockCols columns, sized so that the accumulators,
// the column packets and a broadcast fit the vector registers: 24 + 3 + 1 of AVX-512's 32,
// 12 + 3 + 1 of AVX's 16, and 8 + 4 + 1 of SSE2's 16 (a packet of four is two registers there).
#if defined(EIGEN_VECTORIZE_AVX512)
constexpr int kBlockPackets = 3;
constexpr int kBlockCols = 8;
#elif defined(EIGEN_VECTORIZE_AVX)
constexpr int kBlockPackets = 3;
constexpr int kBlockCols = 4;
#else
constexpr int kBlockPackets = 2;
constexpr int kBlockCols = 2;
#endif

// D(0 : kLanes RowPackets, 0 : Cols) = sum_k P(0 : kLanes RowPackets, k) w(k, c), k < depth:
// a block of the product held in registers, P's column k at p + k ld, D's column c at d + c ldd.
template <int RowPackets, int Cols, typename Weight>
void product_block(const double* p, int ld, int depth, const Weight& weight, double* d, int ldd) {
  Lanes acc[RowPackets][Cols];
  for (auto& row : acc) {
    for (Lanes& a : row) a.setZero();
  }
  for (int k = 0; k < depth; ++k) {
    const double* pk = p + static_cast<Eigen::Index>(k) * ld;
    Lanes column[RowPackets];
    for (int r = 0; r < RowPackets; ++r) column[r] = load(pk + kLanes * r);
    for (int c = 0; c < Cols; ++c) {
      const double w = weight(k, c);
      for (int r = 0; r < RowPackets; ++r) acc[r][c] += column[r] * w;
    }
  }
  for (int c = 0; c < Cols; ++c) {
    for (int r = 0; r < RowPackets; ++r) {
      store(d + static_cast<Eigen::Index>(c) * ldd + kLanes * r, acc[r][c]);
    }
  }
}

// The block for a run-time column count cols <= MaxCols (the last block of a matrix is narrower).
template <int RowPackets, int MaxCols, typename Weight>
void product_block_of(int cols, const double* p, int ld, int depth, const Weight& weight, double* d,
                      int ldd) {
  if constexpr (MaxCols > 1) {
    if (cols < MaxCols) {
      product_block_of<RowPackets, MaxCols - 1>(cols, p, ld, depth, weight, d, ldd);
      return;
    }
  }
  product_block<RowPackets, MaxCols>(p, ld, depth, weight, d, ldd);
}

// D(row_begin : stride, c0 : c0 + cols) = P(row_begin :, :) W(:, c0 : c0 + cols), with P
// padded (stride rows), W given by weight(k, c) for c relative to c0 and D with P's stride.
template <typename Weight>
void product_columns(const double* p, int stride, int row_begin, int depth, int cols,
                     const Weight& weight, double* d_c0) {
  for (int r0 = row_begin; r0 < stride; r0 += kBlockPackets * kLanes) {
    switch (std::min(kBlockPackets, (stride - r0) / kLanes)) {
      case 1:
        product_block_of<1, kBlockCols>(cols, p + r0, stride, depth, weight, d_c0 + r0, stride);
        break;
      case 2:
        product_block_of<2, kBlockCols>(cols, p + r0, stride, depth, weight, d_c0 + r0, stride);
        break;
      default:
        product_block_of<3, kBlockCols>(cols, p + r0, stride, depth, weight, d_c0 + r0, stride);
        break;
    }
  }
}

// Q(r0 : r0 + kLanes RowPackets, j) -= sum_{k < j} Q(r0 :, k) Q(j, k) / d_k: one block of the
// left-looking LDL^T's column update, in registers, with even and odd k in two sums so that
// the dependency chains are half as long.
template <int RowPackets>
void subtract_previous_columns(PaddedMatrix& Q, const double* inverse_pivots, int j, int r0) {
  Lanes even[RowPackets];
  Lanes odd[RowPackets];
  double* q_j = Q.col(j) + r0;
  for (int r = 0; r < RowPackets; ++r) {
    even[r] = load(q_j + kLanes * r);
    odd[r].setZero();
  }
  int k = 0;
  for (; k + 1 < j; k += 2) {
    const double* q_k = Q.col(k) + r0;
    const double* q_k1 = Q.col(k + 1) + r0;
    const double w = Q(j, k) * inverse_pivots[k];
    const double w1 = Q(j, k + 1) * inverse_pivots[k + 1];
    for (int r = 0; r < RowPackets; ++r) {
      even[r] -= load(q_k + kLanes * r) * w;
      odd[r] -= load(q_k1 + kLanes * r) * w1;
    }
  }
  if (k < j) {
    const double* q_k = Q.col(k) + r0;
    const double w = Q(j, k) * inverse_pivots[k];
    for (int r = 0; r < RowPackets; ++r) even[r] -= load(q_k + kLanes * r) * w;
  }
  for (int r = 0; r < RowPackets; ++r) store(q_j + kLanes * r, even[r] + odd[r]);
}

}  // namespace

PaddedMatrix::PaddedMatrix(int rows, int cols, int stride_rows)
    : rows_(rows),
      storage_(Eigen::MatrixXd::Zero(padded_rows(std::max(rows, stride_rows)), cols)) {}

void PaddedMatrix::assign(const Eigen::MatrixXd& M, const Eigen::VectorXd& column_scale) {
  assert(M.rows() == rows_ && M.cols() == cols() && column_scale.size() == cols());
  for (int j = 0; j < cols(); ++j) {
    const double* from = M.data() + static_cast<Eigen::Index>(j) * rows_;
    double* to = col(j);
    const double scale = column_scale(j);
    for_row_packets(rows_, [&](auto width, Eigen::Index i) {
      constexpr int W = decltype(width)::value;
      hk::controller::store<W>(to + i, hk::controller::load<W>(from + i) * scale);
    });
  }
}

void product(const PaddedMatrix& P, const Eigen::MatrixXd& W, PaddedMatrix& D) {
  const int depth = static_cast<int>(W.rows());
  const int n = static_cast<int>(W.cols());
  assert(P.cols() == depth && D.rows() == P.rows() && D.cols() == n && D.stride() == P.stride());
  for (int c0 = 0; c0 < n; c0 += kBlockCols) {
    const double* w_block = W.data() + static_cast<Eigen::Index>(c0) * depth;
    const auto weight = [&](int k, int c) { return w_block[c * depth + k]; };
    product_columns(P.col(0), P.stride(), 0, depth, std::min(kBlockCols, n - c0), weight,
                    D.col(c0));
  }
}

void lower_gram(const PaddedMatrix& L, double reg, PaddedMatrix& Q) {
  const int n = L.rows();
  assert(Q.rows() >= n && Q.cols() == n && Q.stride() == L.stride());
  const int stride = L.stride();
  const double* l = L.col(0);
  for (int c0 = 0; c0 < n; c0 += kBlockCols) {
    const auto weight = [&](int k, int c) { return l[k * stride + c0 + c]; };
    const int row_begin = c0 - c0 % kLanes;  // the packet that holds row c0
    product_columns(l, stride, row_begin, L.cols(), std::min(kBlockCols, n - c0), weight,
                    Q.col(c0));
  }
  for (int j = 0; j < n; ++j) Q(j, j) += reg;
}

bool ldlt_in_place(PaddedMatrix& Q, Eigen::VectorXd& inverse_pivots) {
  const int n = Q.cols();
  const int stride = Q.stride();
  assert(Q.rows() >= n && inverse_pivots.size() == n);
  // A pivot this small against its diagonal entry is rounding noise of an exact zero.
  const double singular = 4.0 * n * std::numeric_limits<double>::epsilon();
  double* inverse = inverse_pivots.data();
  for (int j = 0; j < n; ++j) {
    double* q_j = Q.col(j);
    const int block = j - j % kLanes;  // rows above j in this packet are scratch
    const double diagonal = q_j[j];
    // Column j minus the columns before it (left-looking): Q(:, j) -= G(:, 0:j) D^-1 G(j, 0:j)^T.
    for (int r0 = block; r0 < stride; r0 += kBlockPackets * kLanes) {
      switch (std::min(kBlockPackets, (stride - r0) / kLanes)) {
        case 1:
          subtract_previous_columns<1>(Q, inverse, j, r0);
          break;
        case 2:
          subtract_previous_columns<2>(Q, inverse, j, r0);
          break;
        default:
          subtract_previous_columns<3>(Q, inverse, j, r0);
          break;
      }
    }
    const double pivot = q_j[j];
    if (!(pivot > singular * diagonal) || !std::isfinite(pivot)) return false;
    inverse[j] = 1.0 / pivot;
  }
  return true;
}

void ldlt_back_solve(const PaddedMatrix& G, const Eigen::VectorXd& inverse_pivots,
                     PaddedVector& u) {
  const int n = G.cols();
  const int stride = G.stride();
  assert(u.size() == stride && inverse_pivots.size() == n);
  double* w = u.data();
  // D^-1 G^T u = z from the last block up: the block's columns dotted with the solved rows
  // below it, then the block itself, row by row from its end. Rows of u at n and below are
  // read as zero.
  for (int i = n; i < stride; ++i) w[i] = 0.0;
  const int last_base = (n - 1) / kLanes * kLanes;
  for (int base = last_base; base >= 0; base -= kLanes) {
    const int end = std::min(base + kLanes, n);
    for (int c = base; c < end; ++c) {
      Lanes acc = Lanes::Zero();
      for (int r = base + kLanes; r < stride; r += kLanes) {
        acc += load(G.col(c) + r).cwiseProduct(load(w + r));
      }
      w[c] -= acc.sum();
    }
    for (int i = end - 1; i >= base; --i) {
      // The entry solved last (r = i + 1) comes last, so the rest of the sum need not wait.
      const double* g_i = G.col(i);
      double s = w[i];
      for (int r = end - 1; r > i; --r) s -= g_i[r] * w[r];
      w[i] = s * inverse_pivots(i);
    }
  }
}

void transposed_product(const PaddedMatrix& M, const PaddedVector& u, Eigen::VectorXd& out) {
  const int cols = M.cols();
  const int stride = M.stride();
  assert(u.size() == stride && out.size() == cols);
  const double* v = u.data();
  int j = 0;
  for (; j + kLanes <= cols; j += kLanes) {
    Lanes acc[kLanes];
    for (Lanes& a : acc) a.setZero();
    for (int r = 0; r < stride; r += kLanes) {
      const Lanes ur = load(v + r);
      for (int c = 0; c < kLanes; ++c) acc[c] += load(M.col(j + c) + r).cwiseProduct(ur);
    }
    for (int c = 0; c < kLanes; ++c) out(j + c) = acc[c].sum();
  }
  for (; j < cols; ++j) {
    Lanes acc = Lanes::Zero();
    for (int r = 0; r < stride; r += kLanes) acc += load(M.col(j) + r).cwiseProduct(load(v + r));
    out(j) = acc.sum();
  }
}

}  // namespace hk::controller::padded
