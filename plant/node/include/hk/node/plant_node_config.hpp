// SPDX-License-Identifier: Apache-2.0
#pragma once
// What hk-plant's flags (or its --config file) configure beside the plant itself: the node's loop.

#include <cstdint>

#include "hk/common/daemon_options.hpp"

namespace hk::node {

// name, mode, domain and wait_readers (hk/sensors readers before the first frame): NodeBasics.
struct PlantNodeConfig : hk::common::NodeBasics {
  int control_interval = 2;       // physics steps per sensor frame
  double motor_deadline_s = 0.0;  // realtime; 0: five control periods
  double resend_s = 0.2;          // lockstep: an unanswered frame goes again after this
  double answer_timeout_s = 60;   // lockstep: give up (exit 1) without an answer this long; 0 never
  std::uint64_t frames = 0;       // stop after this many frames (0: until a signal)
  double wait_readers_timeout_s = 30.0;
};

}  // namespace hk::node
