// SPDX-License-Identifier: Apache-2.0
#include "hk/common/fixed_rate_loop.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace hk::common {
namespace {

timespec to_timespec(std::int64_t ns) {
  timespec t{};
  t.tv_sec = static_cast<time_t>(ns / kNsPerSecond);
  t.tv_nsec = static_cast<long>(ns % kNsPerSecond);
  return t;
}

}  // namespace

std::int64_t monotonic_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * kNsPerSecond + t.tv_nsec;
}

std::uint64_t wall_clock_ns() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<std::uint64_t>(t.tv_sec) * 1000000000ull +
         static_cast<std::uint64_t>(t.tv_nsec);
}

FixedRateLoop::FixedRateLoop(double rate_hz) {
  if (!(rate_hz > 0.0 && rate_hz <= kMaxRateHz)) {
    throw std::invalid_argument("loop rate must be in (0, " + std::to_string(kMaxRateHz) +
                                "] Hz, got " + std::to_string(rate_hz));
  }
  period_ns_ = period_of(rate_hz);
  next_deadline_ns_ = monotonic_ns() + period_ns_;
}

void FixedRateLoop::wait_next() {
  const timespec deadline = to_timespec(next_deadline_ns_);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
  }
  const std::int64_t now = monotonic_ns();
  stats_.wakeup.record(now - next_deadline_ns_);
  ++stats_.ticks;
  next_deadline_ns_ += period_ns_;
  if (now >= next_deadline_ns_) {
    // Overrun: skip every deadline already behind us, resume on the next boundary ahead.
    ++stats_.overruns;
    const std::int64_t behind = (now - next_deadline_ns_) / period_ns_ + 1;
    stats_.skipped_periods += static_cast<std::uint64_t>(behind);
    next_deadline_ns_ += behind * period_ns_;
  }
}

void FixedRateLoop::rephase(std::int64_t anchor_ns) {
  const std::int64_t now = monotonic_ns();
  std::int64_t k = (now - anchor_ns) / period_ns_;  // truncated towards zero
  if (anchor_ns + k * period_ns_ > now) --k;        // floor
  next_deadline_ns_ = anchor_ns + (k + 1) * period_ns_;
}

RealtimeSetup request_realtime(int priority, bool lock_memory) {
  RealtimeSetup setup;
  sched_param param{};
  param.sched_priority = priority;
  std::string fifo_reason;
  if (sched_setscheduler(0, SCHED_FIFO, &param) == 0) {
    setup.fifo = true;
  } else {
    fifo_reason = std::strerror(errno);
  }
  std::string lock_reason = "not requested";
  if (lock_memory) {
    setup.memory_locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
    if (!setup.memory_locked) lock_reason = std::strerror(errno);
  }
  setup.message = setup.fifo ? "SCHED_FIFO priority " + std::to_string(priority)
                             : "no SCHED_FIFO (" + fifo_reason + "; running SCHED_OTHER)";
  setup.message +=
      setup.memory_locked ? ", memory locked" : ", memory not locked (" + lock_reason + ")";
  return setup;
}

}  // namespace hk::common
