// SPDX-License-Identifier: Apache-2.0
#pragma once
// hk-plant's own flags (CLI11), defined once: for the daemon and for hk-experiment, which reads a
// scenario's [plant] table through them, so that both build the same plant from the same file.

#include <CLI/CLI.hpp>

#include "hk/node/plant_node_config.hpp"
#include "hk/plant/plant_config.hpp"

namespace hk::node {

struct PlantFlags {
  hk::plant::PlantConfig plant;
  bool sensors_given = false;
};

// --robot, --sensors, --env, --step, --control-interval, --noise, --seed, --motor-deadline,
// --resend, --frames, --wait-readers-timeout.
void add_plant_flags(CLI::App& app, PlantFlags& flags, PlantNodeConfig& node);

// After parsing: the plant configuration, with the robot's own sensor set when --sensors was not
// given (wheel for the wheeled robot, axis for the sphere).
hk::plant::PlantConfig plant_config(const PlantFlags& flags);

}  // namespace hk::node
