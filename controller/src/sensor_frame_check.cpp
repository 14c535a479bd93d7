// SPDX-License-Identifier: Apache-2.0
#include "hk/controller/sensor_frame_check.hpp"

#include <cmath>
#include <cstdio>

namespace hk::controller {

bool check_sensor_frame(const double* x, std::size_t n, unsigned motors,
                        const SensorFrameLimits& limits, char* reason, std::size_t size) {
  if (n < 1 || n > static_cast<std::size_t>(limits.max_sensors) || motors < 1 ||
      motors > static_cast<unsigned>(limits.max_motors)) {
    std::snprintf(reason, size, "%zu sensors and %u motors: outside 1..%d and 1..%d", n, motors,
                  limits.max_sensors, limits.max_motors);
    return false;
  }
  if (limits.sensors > 0 && static_cast<int>(n) != limits.sensors) {
    std::snprintf(reason, size, "expected %d sensors, got %zu", limits.sensors, n);
    return false;
  }
  if (limits.motors > 0 && static_cast<int>(motors) != limits.motors) {
    std::snprintf(reason, size, "expected %d motors, got %u", limits.motors, motors);
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i])) {
      std::snprintf(reason, size, "x[%zu] is not finite", i);
      return false;
    }
    if (std::abs(x[i]) > limits.max_abs) {
      std::snprintf(reason, size, "|x[%zu]| = %.3g exceeds --max-abs-sensor %.3g", i,
                    std::abs(x[i]), limits.max_abs);
      return false;
    }
  }
  return true;
}

}  // namespace hk::controller
