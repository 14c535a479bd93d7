// SPDX-License-Identifier: Apache-2.0
#include "hk/monitor/model_matrix_analysis.hpp"

#include <Eigen/LU>

namespace hk::monitor {

ModelMatrixAnalysis::ModelMatrixAnalysis(int rows, int cols)
    : a_(rows, cols), svd_(rows, cols, Eigen::ComputeThinU | Eigen::ComputeThinV) {
  summary_.singular_values.resize(static_cast<std::size_t>(std::min(rows, cols)));
}

const ModelMatrixSummary& ModelMatrixAnalysis::analyse(const double* row_major) {
  a_ = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      row_major, a_.rows(), a_.cols());
  svd_.compute(a_);
  const Eigen::VectorXd& s = svd_.singularValues();
  for (Eigen::Index i = 0; i < s.size(); ++i)
    summary_.singular_values[static_cast<std::size_t>(i)] = s(i);
  summary_.det = a_.rows() == a_.cols() ? a_.determinant() : s.prod();
  summary_.smallest_over_largest = s(0) > 0 ? s(s.size() - 1) / s(0) : 0.0;
  return summary_;
}

}  // namespace hk::monitor
