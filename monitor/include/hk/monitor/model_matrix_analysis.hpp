// SPDX-License-Identifier: Apache-2.0
#pragma once
// det A and the singular values of the forward model's matrix A (n x m), the paper's "crude
// measure for the degeneracy" of the model (Sec. 4.4, Fig. 5): a deprived model (A near the
// projector alpha p p^T, Eq. 15) has a small singular value and det A near 0.
// For a non-square A, `det` is the product of the singular values (the volume factor).

#include <vector>

#include <Eigen/SVD>

namespace hk::monitor {

struct ModelMatrixSummary {
  double det = 0.0;                     // det A (square), else the product of singular values
  std::vector<double> singular_values;  // descending, min(n, m) of them
  double smallest_over_largest = 0.0;   // 0 for a singular A, 1 for a multiple of an orthogonal A
};

class ModelMatrixAnalysis {
 public:
  ModelMatrixAnalysis(int rows, int cols);

  // A given row-major (as on hk/state). Precondition: rows * cols values.
  const ModelMatrixSummary& analyse(const double* row_major);

 private:
  Eigen::MatrixXd a_;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd_;
  ModelMatrixSummary summary_;
};

}  // namespace hk::monitor
