// SPDX-License-Identifier: Apache-2.0
#pragma once
// What hk-controller's flags (or its --config file) configure: one robot's controller node.

#include <cstdint>
#include <string>

#include "hk/common/daemon_options.hpp"
#include "hk/controller/parameter_table.hpp"

namespace hk::node {

// name, mode, domain and wait_readers (hk/motors readers before the first answer): NodeBasics.
struct ControllerNodeConfig : hk::common::NodeBasics {
  double rate_hz = 50.0;       // realtime: control rate
  int sensors = 0;             // n (0: from the first sensor frame)
  int motors = 0;              // m (0: the plant's motor count in the first frame)
  std::string checkpoint;      // "" : none
  std::string checkpoint_dir;  // a fleet's: DIR/NAME.json per robot ("": none)
  std::uint64_t checkpoint_every = 1000;
  bool fresh = false;
  std::uint64_t state_every = 10;  // hk/state every this many steps (0: never)
  double sensor_deadline_s = 0.0;  // 0: five periods (realtime) or 1 s (lockstep)
  double max_abs_sensor = 1e6;
  std::uint64_t steps = 0;     // stop after this many answers (0: until a signal)
  double idle_exit_s = 0.0;    // exit after this long without a frame (0: never)
  std::string record_sensors;  // CSV files ("": none)
  std::string record_motors;
  hk::controller::ControllerParams params;

  // The sensor deadline in force: the flag, or its default for the mode.
  double sensor_deadline() const {
    if (sensor_deadline_s > 0) return sensor_deadline_s;
    return mode == hk::common::LoopMode::kRealtime ? 5.0 / rate_hz : 1.0;
  }
};

}  // namespace hk::node
