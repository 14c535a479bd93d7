// SPDX-License-Identifier: Apache-2.0
#pragma once
// hk/health, the same way for every daemon with a loop: one DaemonHealth sample a second with the
// figures its loop handed over (HealthFigures: fixed-size, copied without allocation), the step
// rate since the previous sample, and a note saying what the daemon is doing now. publish() is
// for the telemetry thread (it writes to DDS); loop_figures() is real-time safe.

#include <cstdint>
#include <string>
#include <string_view>

#include "hk/common/dds_participant.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "observationPubSubTypes.h"

namespace hk::common {

// The fixed-rate loop's overruns and wake-up latency (p50, p99, max) in microseconds.
struct LoopFigures {
  bool measured = false;  // false in lockstep (no fixed-rate loop)
  std::uint64_t overruns = 0;
  double wakeup_p50_us = 0, wakeup_p99_us = 0, wakeup_max_us = 0;
};
LoopFigures loop_figures(const LoopStats& stats);

struct HealthFigures {
  std::uint64_t steps = 0;  // frames (plant) or controller steps
  std::uint64_t deadline_misses = 0;
  std::uint64_t rejected_frames = 0;
  bool learning_frozen = false;
  LoopFigures loop;
};

class HealthPublisher {
 public:
  // `daemon`: "plant" or "controller" (the sample's second key).
  HealthPublisher(DdsParticipant& participant, const std::string& robot, const char* daemon);
  void publish(const HealthFigures& figures, std::string_view note, std::int64_t now_ns);

 private:
  TopicWriter<hk::DaemonHealth, hk::DaemonHealthPubSubType> writer_;
  hk::DaemonHealth sample_;
  std::uint64_t last_steps_ = 0;
  std::int64_t last_ns_ = 0;
};

}  // namespace hk::common
