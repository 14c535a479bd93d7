// SPDX-License-Identifier: Apache-2.0
#pragma once
// The motor log: hk-replay's output and hk-controller's --record-motors, one format for both
// (docs/design.md, "The reference step"): a header "step,y0,...,y{m-1},E", then one row per step
// with 17 significant digits; and the sensor log (hk-controller's --record-sensors, hk-replay's
// input, read by sensor_log.hpp): n comma-separated values a row.

#include <cstdint>
#include <cstdio>

namespace hk::controller {

void write_motor_log_header(std::FILE* out, int motors);
void write_motor_log_row(std::FILE* out, std::uint64_t step, const double* y, int motors, double E);
void write_sensor_log_row(std::FILE* out, const double* x, int sensors);

}  // namespace hk::controller
