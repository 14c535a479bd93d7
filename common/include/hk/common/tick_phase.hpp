// SPDX-License-Identifier: Apache-2.0
#pragma once
// Where a fixed-rate loop that serves its peers' frames should tick, so that no tick races a
// frame's arrival: a tick that comes just as a frame arrives takes it in one period and none in
// the next, or two in one (the older dropped). The realtime controller serves the frames of one
// plant or of many (a fleet's robots, each plant at a phase of its own), all at its own rate.
//
// The arrival phase of robot i is its newest frame's arrival time modulo the period P. The loop
// should tick in the middle of the widest gap between the phases of the robots heard from lately
// (those whose newest frame is at most kLiveTicks periods old): half a period after them for one
// plant, between the clusters for several. TickPhase says when to move the ticks (rephase()):
//   - at the first frames, and at the first after kSilentTicks ticks without any;
//   - when in kCloseTicks of the last kCloseWindow ticks the tick is within P / 8 of some live
//     robot's arrival phase (a plant's clock drifting against ours, a plant restarted at another
//     phase, a new plant; counted over a window, so that arrivals jittering about the margin
//     count too), and only if the widest gap's middle is at least P / 16 farther from every phase
//     than the tick is now: phases spread all over the period (many plants) move nothing.
// Plain arithmetic on CLOCK_MONOTONIC nanoseconds, no clock read: unit-tested with simulated
// plants. Real-time safe: no allocation after construction (the sort works in place).

#include <cstdint>
#include <vector>

namespace hk::common {

class TickPhase {
 public:
  static constexpr int kLiveTicks = 5;
  static constexpr int kSilentTicks = 5;
  static constexpr int kCloseTicks = 10;
  static constexpr int kCloseWindow = 16;

  // Preconditions: period_ns > 0, robots >= 1.
  TickPhase(std::int64_t period_ns, int robots);

  // Robot `robot` (0 .. robots-1) has a frame at this tick that arrived at `arrived_ns`.
  void arrived(int robot, std::int64_t arrived_ns);
  // After the tick of deadline `tick_ns`: true when the loop should move its deadlines to
  // `anchor_ns` + k P (FixedRateLoop::rephase).
  bool rephase(std::int64_t tick_ns, std::int64_t& anchor_ns);

  // The smallest distance (ns) from the phase of `tick_ns` to a live robot's arrival phase at
  // the last rephase() call; P / 2 when none is live.
  std::int64_t margin_ns() const { return margin_ns_; }

 private:
  std::int64_t phase_of(std::int64_t t) const;
  std::int64_t distance(std::int64_t phase_a, std::int64_t phase_b) const;
  // The middle of the widest gap between the live phases (an arrival time plus half the gap),
  // and half that gap.
  std::int64_t widest_gap_middle(std::int64_t& half_gap_ns);

  const std::int64_t period_ns_;
  std::vector<std::int64_t> newest_ns_;  // per robot; 0: none yet
  std::vector<std::int64_t> live_;       // scratch: the live robots' arrival times
  bool heard_this_tick_ = false;
  bool phased_ = false;
  int silent_ticks_ = 0;
  std::uint32_t close_history_ = 0;  // bit k: the tick k ticks ago was close
  std::int64_t margin_ns_ = 0;
};

}  // namespace hk::common
