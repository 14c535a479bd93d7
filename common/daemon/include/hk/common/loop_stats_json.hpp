// SPDX-License-Identifier: Apache-2.0
#pragma once
// A daemon's realtime loop in its --stats-json: ticks, overruns, and the percentiles (us) of its
// wake-ups after their deadlines and of its passes (a tick's wake-up to its writes done).

#include <cstdint>

#include <nlohmann/json.hpp>

#include "hk/common/latency_histogram.hpp"

namespace hk::common {

inline nlohmann::json loop_stats_json(const LatencyHistogram& wakeup, const LatencyHistogram& pass,
                                      std::uint64_t overruns) {
  return {{"loop_ticks", wakeup.count()},
          {"overruns", overruns},
          {"wakeup_p50_us", wakeup.quantile_us(0.5)},
          {"wakeup_p99_us", wakeup.quantile_us(0.99)},
          {"wakeup_max_us", wakeup.max_ns() / 1000.0},
          {"loop_p50_us", pass.quantile_us(0.5)},
          {"loop_p99_us", pass.quantile_us(0.99)},
          {"loop_max_us", pass.max_ns() / 1000.0}};
}

}  // namespace hk::common
