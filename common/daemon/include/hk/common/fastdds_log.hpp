// SPDX-License-Identifier: Apache-2.0
#pragma once
// Fast DDS's own log through a RateLimitedLog (rate_limited_log.hpp): its consumers are replaced
// by one that groups entries by Fast DDS category, logs the first few of each in full and then a
// summary every 10 s, so that a peer sending, say, oversized samples cannot flood the daemon's
// log (one error per sample: 23,000 lines in 3 s before this), and nothing goes silent either.
// Lines look like "hk-controller: fast-dds RTPS_READER Error: <message>". Call once at start-up,
// before the participant is created (DdsParticipant does). Messages are escaped and cut
// (log_excerpt): Fast DDS quotes names that remote participants announce.

#include <cstdint>
#include <string>

namespace hk::common {

void route_fastdds_log(const std::string& prefix);

// Prints the summaries that are due (call it periodically, as with RateLimitedLog::tick): Fast
// DDS consumes an entry only when it logs one, so without ticks a flood that stopped would never
// be summarised.
void tick_fastdds_log(std::int64_t now_ns);

}  // namespace hk::common
