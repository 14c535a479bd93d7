// SPDX-License-Identifier: Apache-2.0
#pragma once
// hk/health, the same way for every daemon with a loop: one DaemonHealth sample a second with the
// figures its loop handed over (HealthFigures: fixed-size, copied without allocation), the step
// rate since the previous sample, and a note saying what the daemon is doing now. publish() is
// for the telemetry thread (it writes to DDS); loop_figures() is real-time safe.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hk/common/dds_participant.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/fixed_text.hpp"
#include "hk/common/handoff_queue.hpp"
#include "hk/common/pinned_reader.hpp"
#include "hk/common/rate_limited_log.hpp"
#include "hk/common/robot_roster.hpp"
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

// The newest figures a loop handed over, for the telemetry thread: post() is real-time safe (a
// full box drops: the next second brings newer ones), latest() gives the newest so far.
template <typename T>
class HealthMailbox {
 public:
  HealthMailbox() = default;
  // Slots made as copies of `prototype`: a T that holds vectors (a fleet's) is assigned in place,
  // without allocating, when its sizes stay the prototype's.
  explicit HealthMailbox(const T& prototype) : box_(2, prototype), newest_(prototype) {}
  void post(const T& figures) {
    box_.push([&](T& slot) { slot = figures; }, HandoffWait::kNever);
  }
  // nullptr until the loop has posted once.
  const T* latest() {
    while (box_.pop(newest_)) seen_ = true;
    return seen_ ? &newest_ : nullptr;
  }

 private:
  HandoffQueue<T> box_{2};
  T newest_{};
  bool seen_ = false;
};

// What the health note says of a daemon's loop-topic reader: the newest rejection (for 10 s), or
// the other writers of this robot's frames (a second plant for the controller, a second
// controller for the plant: `peer`), which are also logged through `log`, rate-limited per
// `subject` (the robot's index in a fleet's log, else 0). Returns
// false when neither applies (the daemon's own state is the note), and sets `others` to the most
// other writers seen now.
bool describe_loop_reader(const PinnedReaderCounters& c, std::int64_t now_ns, const char* peer,
                          const char* frames, const std::string& robot, RateLimitedLog& log,
                          int subject, FixedText<128>& note, int& others);

// One writer for a daemon's robots (one, or a fleet: robot_roster.hpp), in their partitions.
class HealthPublisher {
 public:
  // `daemon`: "plant" or "controller" (the sample's second key).
  HealthPublisher(DdsParticipant& participant, const std::string& robot, const char* daemon);
  HealthPublisher(DdsParticipant& participant, const RobotRoster& robots, const char* daemon);
  // The sample of `robot` (an index of the roster).
  void publish(const HealthFigures& figures, std::string_view note, std::int64_t now_ns,
               int robot = 0);

 private:
  struct Robot {
    hk::DaemonHealth sample;
    std::uint64_t last_steps = 0;
    std::int64_t last_ns = 0;
  };
  TopicWriter<hk::DaemonHealth, hk::DaemonHealthPubSubType> writer_;
  std::vector<Robot> robots_;
};

}  // namespace hk::common
