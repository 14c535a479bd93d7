// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "kernels/motor_tanh.hpp"

namespace {

// The largest error of MotorTanh against std::tanh over z, in units of the result's ulp.
double worst_ulps(const Eigen::VectorXd& z) {
  hk::controller::MotorTanh g(static_cast<int>(z.size()));
  Eigen::VectorXd y(z.size());
  g.apply(z, y);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    const double expected = std::tanh(z(i));
    const double ulp = std::nextafter(std::abs(expected), 2.0) - std::abs(expected);
    worst = std::max(worst, std::abs(y(i) - expected) / ulp);
  }
  return worst;
}

}  // namespace

TEST_CASE("MotorTanhIsWithinTenUlpOfStdTanh", "[motor_tanh]") {
  SECTION("evenly spaced over [-25, 25]") {
    Eigen::VectorXd z = Eigen::VectorXd::LinSpaced(200001, -25.0, 25.0);
    CHECK(worst_ulps(z) <= 10.0);
  }
  SECTION("log-spaced magnitudes from 1e-300 to 1e300, both signs") {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> exponent(-300.0, 300.0);
    Eigen::VectorXd z(100000);
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      z(i) = std::pow(10.0, exponent(rng)) * (i % 2 == 0 ? 1.0 : -1.0);
    }
    CHECK(worst_ulps(z) <= 10.0);
  }
  SECTION("around the switch to the linear branch and the clamp") {
    Eigen::VectorXd z(8);
    z << 1e-9, -1e-9, 0.999e-9, 1.001e-9, 19.99, 20.0, 20.01, -20.0;
    CHECK(worst_ulps(z) <= 10.0);
  }
}

TEST_CASE("MotorTanhKeepsZeroSignAndSaturation", "[motor_tanh]") {
  const int m = GENERATE(1, 3, 8, 13);
  INFO("m = " << m);
  hk::controller::MotorTanh g(m);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(m);
  Eigen::VectorXd y(m);
  g.apply(z, y);
  CHECK(y.cwiseAbs().maxCoeff() == 0.0);
  z.setConstant(1e6);
  z(0) = -1e6;
  g.apply(z, y);
  CHECK(y(0) == -1.0);
  CHECK(y.tail(m - 1).cwiseEqual(1.0).all());
  CHECK(y.allFinite());
}
