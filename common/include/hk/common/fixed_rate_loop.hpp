// SPDX-License-Identifier: Apache-2.0
#pragma once
// A fixed-rate loop on CLOCK_MONOTONIC with absolute deadlines (clock_nanosleep TIMER_ABSTIME):
// period k ends at start + k * period_ns, so sleep jitter never accumulates into drift.
//
//   FixedRateLoop loop(50.0);            // Hz
//   while (running) { loop.wait_next(); read(); update(); write(); }
//
// An overrun is a wake-up after the following deadline had already passed (the body took longer
// than a period). Catch-up policy: the missed deadlines are skipped (counted in
// skipped_periods) and the loop resumes on the next period boundary in the future, so a slow
// step never causes a burst of back-to-back steps. wait_next() allocates nothing and is
// real-time safe.

#include <cmath>
#include <cstdint>
#include <string>

#include <time.h>

#include "hk/common/latency_histogram.hpp"

namespace hk::common {

struct LoopStats {
  std::uint64_t ticks = 0;            // completed wait_next() calls
  std::uint64_t overruns = 0;         // wake-ups that found the next deadline already passed
  std::uint64_t skipped_periods = 0;  // deadlines dropped by the catch-up policy
  LatencyHistogram wakeup;            // how late each wake-up was after its deadline
};

class FixedRateLoop {
 public:
  // Throws std::invalid_argument unless 0 < rate_hz <= kMaxRateHz.
  explicit FixedRateLoop(double rate_hz);

  static constexpr double kMaxRateHz = 10000.0;

  // Sleeps until the next deadline; the first call returns one period after construction.
  void wait_next();
  // Moves the deadlines to anchor_ns + k * period (k whole): the next one is the first of them
  // after now, so the current period may end early, once. For a loop that serves a peer's
  // frames: ticks half a period after they arrive never race their arrival.
  void rephase(std::int64_t anchor_ns);

  std::int64_t period_ns() const { return period_ns_; }
  // The period of a loop at `rate_hz` (what period_ns() of such a loop returns).
  static std::int64_t period_of(double rate_hz) {
    return static_cast<std::int64_t>(std::llround(1e9 / rate_hz));
  }
  // CLOCK_MONOTONIC time at which the next wait_next() returns (unless already passed).
  std::int64_t next_deadline_ns() const { return next_deadline_ns_; }
  const LoopStats& stats() const { return stats_; }

 private:
  std::int64_t period_ns_;
  std::int64_t next_deadline_ns_;
  LoopStats stats_;
};

inline constexpr std::int64_t kNsPerSecond = 1'000'000'000;

// CLOCK_MONOTONIC in nanoseconds.
std::int64_t monotonic_ns();

// CLOCK_REALTIME in nanoseconds since the epoch: the wall stamps of samples on the wire.
std::uint64_t wall_clock_ns();

// Asks for SCHED_FIFO at `priority` and, when `lock_memory`, mlockall(MCL_CURRENT | MCL_FUTURE)
// for this process. Never fails hard: says what it got, so a daemon can log one clear line.
struct RealtimeSetup {
  bool fifo = false;
  bool memory_locked = false;
  std::string message;  // e.g. "SCHED_FIFO priority 80, memory locked" or the reason it was not
};
RealtimeSetup request_realtime(int priority, bool lock_memory);

}  // namespace hk::common
