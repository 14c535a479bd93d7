// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <cmath>

#include "hk/monitor/model_matrix_analysis.hpp"

using hk::monitor::ModelMatrixAnalysis;

TEST_CASE("DeterminantAndSingularValuesOfKnownMatrices", "[monitor][det]") {
  ModelMatrixAnalysis a(2, 2);
  const double identity[4] = {1, 0, 0, 1};
  auto s = a.analyse(identity);
  CHECK(s.det == Approx(1.0));
  CHECK(s.smallest_over_largest == Approx(1.0));

  const double diagonal[4] = {3, 0, 0, -0.5};
  s = a.analyse(diagonal);
  CHECK(s.det == Approx(-1.5));
  CHECK(s.singular_values[0] == Approx(3.0));
  CHECK(s.singular_values[1] == Approx(0.5));

  // The deprived model of Sec. 3.1: A = alpha p p^T with p = (1, 1) / sqrt 2, a projector.
  const double alpha = 0.9;
  const double projector[4] = {alpha / 2, alpha / 2, alpha / 2, alpha / 2};
  s = a.analyse(projector);
  CHECK(s.det == Approx(0.0).margin(1e-15));
  CHECK(s.singular_values[0] == Approx(alpha));
  CHECK(s.smallest_over_largest == Approx(0.0).margin(1e-15));

  const double rotation[4] = {std::cos(0.3), -std::sin(0.3), std::sin(0.3), std::cos(0.3)};
  CHECK(a.analyse(rotation).det == Approx(1.0));
}

TEST_CASE("NonSquareModelUsesTheProductOfSingularValues", "[monitor][det]") {
  ModelMatrixAnalysis a(3, 2);  // n = 3 sensors, m = 2 motors, row-major
  const double m[6] = {2, 0, 0, 3, 0, 0};
  const auto s = a.analyse(m);
  CHECK(s.singular_values.size() == 2);
  CHECK(s.singular_values[0] == Approx(3.0));
  CHECK(s.det == Approx(6.0));
}
