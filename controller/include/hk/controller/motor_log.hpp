// SPDX-License-Identifier: Apache-2.0
#pragma once
// The motor log: hk-replay's output and hk-controller's --record-motors, one format for both
// (docs/design.md, "The reference step"): a header "step,y0,...,y{m-1},E", then one row per step
// with 17 significant digits. (The sensor log, its other format, is in sensor_log.hpp.)

#include <cstdint>
#include <cstdio>

namespace hk::controller {

void write_motor_log_header(std::FILE* out, int motors);
void write_motor_log_row(std::FILE* out, std::uint64_t step, const double* y, int motors, double E);

}  // namespace hk::controller
