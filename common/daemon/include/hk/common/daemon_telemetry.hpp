// SPDX-License-Identifier: Apache-2.0
#pragma once
// The thread beside a daemon's real-time loop that does everything the loop must not: it writes
// the log lines the loop hands over, and runs the daemon's own off-loop work (publishing state and
// health, writing records, taking parameter requests) whenever there is some.
//
// The real-time side only calls log() and wake(): log() formats into a preallocated slot of a
// bounded queue (HandoffQueue: no allocation; with HandoffWait::kNever a full queue drops the
// line and counts it); wake() triggers a guard condition. The thread waits on one Fast DDS WaitSet
// holding that guard and the conditions attach()ed to it (a reader's data), with the next
// whole second as its timeout: `work(now)` runs on every wake-up, `each_second(now)` once a second
// (health), and the lines are written after each. stop() runs the work a last time, writes the
// last lines and joins; it is called by the destructor too.

#include <atomic>
#include <cstdarg>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>

#include "hk/common/daemon_log.hpp"
#include "hk/common/fixed_text.hpp"
#include "hk/common/handoff_queue.hpp"
#include "hk/common/rate_limited_log.hpp"

namespace hk::common {

struct LogRecord {
  LogLevel level = LogLevel::kInfo;
  FixedText<512> text;
};

class DaemonTelemetry {
 public:
  using Work = std::function<void(std::int64_t now_ns)>;
  static constexpr std::size_t kLogLines = 256;

  // `daemon` and `robot` start every line ("hk-controller: rob: "). `wait`: what log() does with
  // a full queue (kNever in realtime mode, kForRoom in lockstep). `subjects`: the robots of a
  // fleet, whose bursts rejections() keeps apart (rate_limited_log.hpp).
  DaemonTelemetry(const std::string& daemon, const std::string& robot, HandoffWait wait,
                  int subjects = 1);
  ~DaemonTelemetry();
  DaemonTelemetry(const DaemonTelemetry&) = delete;
  DaemonTelemetry& operator=(const DaemonTelemetry&) = delete;

  // Before start(): a condition whose trigger wakes the thread (e.g. a reader's status
  // condition). It must outlive stop().
  void attach(eprosima::fastdds::dds::Condition& condition);
  // From `work` only (the thread's own, between waits): stop or go back to waking on a condition,
  // e.g. a reader's while there is no room for what it would bring (a triggered condition that
  // is not served would wake the thread without end).
  void detach(eprosima::fastdds::dds::Condition& condition);
  // `each_second` runs after the rate-limited summaries (rejections(), Fast DDS's log) are due.
  void start(Work work, Work each_second);
  void stop();

  // Real-time safe: the prefix and the printf-formatted text as one line.
  void log(LogLevel level, const char* format, ...) __attribute__((format(printf, 3, 4)));
  void vlog(LogLevel level, const char* format, va_list args) {
    vlog_as(prefix_, level, format, args);
  }
  // The same with another prefix ("hk-controller: fleet-3: "): the lines of one robot of a
  // fleet whose robots share this thread.
  void vlog_as(const std::string& prefix, LogLevel level, const char* format, va_list args);
  // A RateLimitedLog sink (context: this telemetry) whose lines go through this thread's queue,
  // for rate-limited logs of the robots that share it.
  static void queue_sink(void* context, const char* line);
  // The daemon's rate-limited log of rejections and peers: its lines go through this thread's
  // queue, so the real-time thread may count events in it.
  RateLimitedLog& rejections() { return rejections_; }
  // Real-time safe: the thread runs `work` soon.
  void wake();
  HandoffWait wait_policy() const { return wait_; }
  // Lines dropped because the queue was full (realtime mode only).
  std::uint64_t dropped_lines() const { return lines_.dropped(); }

 private:
  bool on_own_thread() const;
  void run();
  void write_lines();

  std::string prefix_;
  HandoffWait wait_;
  HandoffQueue<LogRecord> lines_;
  LogRecord line_;  // the thread's copy of the line it writes
  std::uint64_t reported_drops_ = 0;
  eprosima::fastdds::dds::GuardCondition guard_;
  eprosima::fastdds::dds::WaitSet wait_set_;
  eprosima::fastdds::dds::ConditionSeq active_;
  Work work_, each_second_;
  RateLimitedLog rejections_;
  std::atomic<std::thread::id> thread_id_{};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace hk::common
