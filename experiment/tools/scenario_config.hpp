// SPDX-License-Identifier: Apache-2.0
#pragma once
// A scenario file (deploy/scenarios/ID.toml, or the resolved copy deploy/experiment.sh writes)
// as hk-experiment's ExperimentConfig, read through the daemons' own flag definitions: [plant]
// through hk-plant's (plant_flags.hpp), [controller] through hk-controller's and the parameter
// table's, [monitor] through hk-monitor's analysis flags, [[schedule]] as hk-param reads it. A
// key that none of them knows, or a value they refuse, is an error naming the file, the table
// and the reason; so a scenario the daemons would refuse is refused here too.

#include <string>

#include "hk/experiment/lockstep_experiment.hpp"

namespace hk::experiment {

// Throws std::runtime_error naming `path`. `config.robot`, `out` and `frames` are left as given
// unless the file's [experiment] table has frames (used when `frames` is 0).
void read_scenario(const std::string& path, ExperimentConfig& config);

}  // namespace hk::experiment
