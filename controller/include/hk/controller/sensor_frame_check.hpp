// SPDX-License-Identifier: Apache-2.0
#pragma once
// Whether a sensor vector from the wire may enter the step (docs/design.md, failure behaviour: bad
// input is rejected and counted, never propagated into C or A). A frame is valid when
//   1 <= n <= max_sensors and 1 <= m <= max_motors (m: the motors the plant expects),
//   n and m equal the controller's once it has latched them (sensors, motors > 0),
//   every x_i is finite and |x_i| <= max_abs.
// On rejection `reason` gets a line for logs and health, e.g. "expected 3 sensors, got 6".
// Real-time safe: no allocation (snprintf into the caller's buffer).

#include <cstddef>

namespace hk::controller {

struct SensorFrameLimits {
  int sensors = 0;  // latched n; 0 = not latched yet
  int motors = 0;   // latched m; 0 = not latched yet
  double max_abs = 1e6;
  int max_sensors = 128;
  int max_motors = 128;
};

bool check_sensor_frame(const double* x, std::size_t n, unsigned motors,
                        const SensorFrameLimits& limits, char* reason, std::size_t size);

}  // namespace hk::controller
