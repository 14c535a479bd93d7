// SPDX-License-Identifier: Apache-2.0
#include "hk/controller/sensor_frame_check.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>

using hk::controller::check_sensor_frame;
using hk::controller::SensorFrameLimits;

namespace {

std::string problem(const double* x, std::size_t n, unsigned m, const SensorFrameLimits& l) {
  char reason[160] = {};
  return check_sensor_frame(x, n, m, l, reason, sizeof reason) ? "" : reason;
}

}  // namespace

TEST_CASE("sensor frames are checked against the bounds and the latched dimensions",
          "[sensor_frame_check]") {
  const double x[6] = {0.1, -0.2, 0.3, 0, 0, 0};
  SensorFrameLimits free_limits;
  CHECK(problem(x, 3, 2, free_limits).empty());
  CHECK(problem(x, 0, 2, free_limits) == "0 sensors and 2 motors: outside 1..128 and 1..128");
  CHECK(problem(x, 3, 129, free_limits) == "3 sensors and 129 motors: outside 1..128 and 1..128");
  SensorFrameLimits latched;
  latched.sensors = 3;
  latched.motors = 2;
  CHECK(problem(x, 3, 2, latched).empty());
  CHECK(problem(x, 6, 2, latched) == "expected 3 sensors, got 6");
  CHECK(problem(x, 3, 3, latched) == "expected 2 motors, got 3");
  const double nan[3] = {0, std::numeric_limits<double>::quiet_NaN(), 0};
  CHECK(problem(nan, 3, 2, latched) == "x[1] is not finite");
  const double inf[3] = {0, 0, -std::numeric_limits<double>::infinity()};
  CHECK(problem(inf, 3, 2, latched) == "x[2] is not finite");
  const double big[3] = {2e6, 0, 0};
  CHECK(problem(big, 3, 2, latched) == "|x[0]| = 2e+06 exceeds --max-abs-sensor 1e+06");
  latched.max_abs = 1e7;
  CHECK(problem(big, 3, 2, latched).empty());
  char tiny[8];
  CHECK_FALSE(check_sensor_frame(x, 6, 2, SensorFrameLimits{3, 2}, tiny, sizeof tiny));
  CHECK(std::string(tiny) == "expecte");  // cut to the buffer, never past it
}
