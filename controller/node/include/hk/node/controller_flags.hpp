// SPDX-License-Identifier: Apache-2.0
#pragma once
// hk-controller's own flags (CLI11) beside the parameter table's (controller/tools/
// parameter_flags.hpp), defined once: for the daemon and for hk-experiment, which reads a
// scenario's [controller] table through them.

#include <CLI/CLI.hpp>

#include "hk/node/controller_node_config.hpp"

namespace hk::node {

// --rate, --sensors, --motors, --checkpoint, --checkpoint-every, --fresh, --state-every,
// --sensor-deadline, --max-abs-sensor, --steps, --idle-exit, --record-sensors, --record-motors.
void add_controller_flags(CLI::App& app, ControllerNodeConfig& config);

}  // namespace hk::node
