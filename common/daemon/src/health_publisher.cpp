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
                          int subject, FixedText<128>& note, int& others) {
  // More than one matched (authorised) writer of this robot's frames: a second peer, whether it
  // sends or not.
  const int matched_others = c.matched_writers - 1;
  others = std::max(matched_others, c.other_writers);
  if (matched_others > 0) {
    // The kind is the key of the rate limiter: one literal per peer.
    log.event_of(now_ns, subject,
                 std::string_view(peer) == "plant" ? "another plant" : "another controller",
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
    : HealthPublisher(participant, RobotRoster::of_one(robot), daemon) {}

HealthPublisher::HealthPublisher(DdsParticipant& participant, const RobotRoster& robots,
                                 const char* daemon)
    : writer_(participant, hk::topics::kHealth, robots.partitions(),
              state_writer_qos(robots.size())),
      robots_(static_cast<std::size_t>(robots.size())) {
  const std::int64_t now = monotonic_ns();
  for (int i = 0; i < robots.size(); ++i) {
    Robot& r = robots_[static_cast<std::size_t>(i)];
    r.sample.robot(robots.name(i));
    r.sample.daemon(daemon);
    r.sample.wire_version(hk::WIRE_VERSION_CURRENT);
    r.last_ns = now;
  }
}

void HealthPublisher::publish(const HealthFigures& f, std::string_view note, std::int64_t now_ns,
                              int robot) {
  Robot& r = robots_[static_cast<std::size_t>(robot)];
  hk::DaemonHealth& sample = r.sample;
  const double interval_s = (now_ns - r.last_ns) * 1e-9;
  sample.stamp_ns(wall_clock_ns());
  sample.steps(f.steps);
  sample.rate_hz(interval_s > 0 ? (f.steps - r.last_steps) / interval_s : 0.0);
  sample.deadline_misses(f.deadline_misses);
  sample.rejected_frames(f.rejected_frames);
  sample.learning_frozen(f.learning_frozen);
  if (f.loop.measured) {
    sample.overruns(f.loop.overruns);
    sample.wakeup_latency_p50_us(f.loop.wakeup_p50_us);
    sample.wakeup_latency_p99_us(f.loop.wakeup_p99_us);
    sample.wakeup_latency_max_us(f.loop.wakeup_max_us);
  }
  sample.note(std::string(note.substr(0, hk::REASON_MAX)));
  writer_.write(sample);
  r.last_steps = f.steps;
  r.last_ns = now_ns;
}

}  // namespace hk::common
