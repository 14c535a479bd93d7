// SPDX-License-Identifier: Apache-2.0
#include "hk/common/health_publisher.hpp"

#include <algorithm>

#include "bounds.h"
#include "hk/common/topic_names.hpp"
#include "hk/common/topic_qos.hpp"

namespace hk::common {

LoopFigures loop_figures(const LoopStats& stats) {
  LoopFigures f;
  f.measured = true;
  f.overruns = stats.overruns;
  f.wakeup_p50_us = stats.wakeup.quantile_us(0.5);
  f.wakeup_p99_us = stats.wakeup.quantile_us(0.99);
  f.wakeup_max_us = stats.wakeup.max_ns() / 1000.0;
  return f;
}

bool describe_loop_reader(const PinnedReaderCounters& c, std::int64_t now_ns, const char* peer,
                          const char* frames, const std::string& robot, RateLimitedLog& log,
                          FixedText<128>& note, int& others) {
  // More than one matched (authorised) writer of this robot's frames: a second peer, whether it
  // sends or not.
  const int matched_others = c.matched_writers - 1;
  others = std::max(matched_others, c.other_writers);
  if (matched_others > 0) {
    // The kind is the key of the rate limiter: one literal per peer.
    log.event(now_ns, std::string_view(peer) == "plant" ? "another plant" : "another controller",
              "%d other writer(s) of %s for robot %s: a second %s (this daemon follows one)",
              matched_others, frames, robot.c_str(), peer);
  }
  if (c.invalid > 0 && now_ns - c.last_invalid_ns < 10'000'000'000LL) {
    note.format("rejecting %s: %.100s", frames, c.last_invalid);
    return true;
  }
  if (others > 0) {
    note.format("%d other writers send %s for this robot (a second %s?); following %s", others,
                frames, peer, guid_text(c.writer).c_str());
    return true;
  }
  return false;
}

HealthPublisher::HealthPublisher(DdsParticipant& participant, const std::string& robot,
                                 const char* daemon)
    : writer_(participant, hk::topics::kHealth, robot, state_writer_qos()),
      last_ns_(monotonic_ns()) {
  sample_.robot(robot);
  sample_.daemon(daemon);
  sample_.wire_version(hk::WIRE_VERSION_CURRENT);
}

void HealthPublisher::publish(const HealthFigures& f, std::string_view note, std::int64_t now_ns) {
  const double interval_s = (now_ns - last_ns_) * 1e-9;
  sample_.stamp_ns(wall_clock_ns());
  sample_.steps(f.steps);
  sample_.rate_hz(interval_s > 0 ? (f.steps - last_steps_) / interval_s : 0.0);
  sample_.deadline_misses(f.deadline_misses);
  sample_.rejected_frames(f.rejected_frames);
  sample_.learning_frozen(f.learning_frozen);
  if (f.loop.measured) {
    sample_.overruns(f.loop.overruns);
    sample_.wakeup_latency_p50_us(f.loop.wakeup_p50_us);
    sample_.wakeup_latency_p99_us(f.loop.wakeup_p99_us);
    sample_.wakeup_latency_max_us(f.loop.wakeup_max_us);
  }
  sample_.note(std::string(note.substr(0, hk::REASON_MAX)));
  writer_.write(sample_);
  last_steps_ = f.steps;
  last_ns_ = now_ns;
}

}  // namespace hk::common
