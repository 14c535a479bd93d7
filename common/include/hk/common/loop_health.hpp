// SPDX-License-Identifier: Apache-2.0
#pragma once
// The fixed-rate loop's statistics as they go into a DaemonHealth sample (hk/health): overruns and
// the wake-up latency p50, p99 and max in microseconds. One place for every daemon with a loop.

#include "hk/common/fixed_rate_loop.hpp"
#include "observation.h"

namespace hk::common {

inline void fill_loop_health(const LoopStats& stats, hk::DaemonHealth& health) {
  health.overruns(stats.overruns);
  health.wakeup_latency_p50_us(stats.wakeup.quantile_us(0.5));
  health.wakeup_latency_p99_us(stats.wakeup.quantile_us(0.99));
  health.wakeup_latency_max_us(stats.wakeup.max_ns() / 1000.0);
}

}  // namespace hk::common
