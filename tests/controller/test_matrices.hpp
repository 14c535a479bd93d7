// SPDX-License-Identifier: Apache-2.0
#pragma once
// Seeded random matrices and vectors for the controller tests.

#include <random>

#include <Eigen/Core>

#include "hk/controller/parameter_table.hpp"

namespace hk::test {

inline Eigen::MatrixXd uniform_matrix(Eigen::Index rows, Eigen::Index cols, double amplitude,
                                      std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  Eigen::MatrixXd M(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    for (Eigen::Index j = 0; j < cols; ++j) M(i, j) = u(rng);
  }
  return M;
}

// scale * I (rows x cols) plus uniform random entries of the given amplitude.
inline Eigen::MatrixXd near_identity(Eigen::Index rows, Eigen::Index cols, double scale,
                                     double amplitude, std::mt19937_64& rng) {
  return scale * Eigen::MatrixXd::Identity(rows, cols) + uniform_matrix(rows, cols, amplitude, rng);
}

inline Eigen::VectorXd uniform_vector(Eigen::Index size, double amplitude, std::mt19937_64& rng) {
  return uniform_matrix(size, 1, amplitude, rng);
}

// The largest absolute difference, relative to the largest absolute entry of `reference`.
inline double relative_max_error(const Eigen::MatrixXd& value, const Eigen::MatrixXd& reference) {
  return (value - reference).cwiseAbs().maxCoeff() / reference.cwiseAbs().maxCoeff();
}

// Parameters with every safeguard on (regularised inverse, clipping, damping), small random
// initial matrices and motor noise: a step that exercises every branch of the reference step.
inline hk::controller::ControllerParams safeguarded_params() {
  hk::controller::ControllerParams p;
  p.reg = 1e-3;
  p.clip_c = 0.01;
  p.clip_a = 0.01;
  p.damping = 0.001;
  p.init_random = 0.05;
  p.noise = 0.05;
  return p;
}

}  // namespace hk::test
