// SPDX-License-Identifier: Apache-2.0
#include "hk/common/daemon_telemetry.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstdio>

#include "hk/common/dds_duration.hpp"
#include "hk/common/fastdds_log.hpp"
#include "hk/common/fixed_rate_loop.hpp"

namespace hk::common {

namespace fdds = eprosima::fastdds::dds;

DaemonTelemetry::DaemonTelemetry(const std::string& daemon, const std::string& robot,
                                 HandoffWait wait, int subjects)
    : prefix_(daemon + ": " + robot + ": "),
      wait_(wait),
      lines_(kLogLines),
      rejections_(daemon + ": " + robot, RateLimitedLogSettings{5, 10'000'000'000, subjects},
                  &DaemonTelemetry::queue_sink, this) {
  active_.reserve(8);
  wait_set_.attach_condition(guard_);
}

DaemonTelemetry::~DaemonTelemetry() {
  stop();
  wait_set_.detach_condition(guard_);
}

void DaemonTelemetry::attach(fdds::Condition& condition) { wait_set_.attach_condition(condition); }

void DaemonTelemetry::detach(fdds::Condition& condition) { wait_set_.detach_condition(condition); }

void DaemonTelemetry::start(Work work, Work each_second) {
  work_ = std::move(work);
  each_second_ = std::move(each_second);
  thread_ = std::thread([this] { run(); });
}

void DaemonTelemetry::stop() {
  if (!thread_.joinable()) {
    write_lines();
    return;
  }
  stop_ = true;
  guard_.set_trigger_value(true);
  thread_.join();
  lines_.close();
  write_lines();
}

void DaemonTelemetry::log(LogLevel level, const char* format, ...) {
  va_list args;
  va_start(args, format);
  vlog(level, format, args);
  va_end(args);
}

void DaemonTelemetry::vlog_as(const std::string& prefix, LogLevel level, const char* format,
                              va_list args) {
  if (on_own_thread()) {  // this thread empties the queue: it never waits for room in it
    char text[512];
    std::vsnprintf(text, sizeof text, format, args);
    log_printf(level, "%s%s", prefix.c_str(), text);
    return;
  }
  lines_.push(
      [&](LogRecord& r) {
        r.level = level;
        char text[512];
        std::vsnprintf(text, sizeof text, format, args);
        r.text.format("%s%s", prefix.c_str(), text);
      },
      wait_);
  wake();
}

// The rate-limited log's lines come from the real-time thread, from Fast DDS's listener threads
// (while they hold a reader's lock) and from this thread. None of them may wait for room: the
// listener would stall the reader, and this thread is the one that makes room. A full queue drops
// the line and counts it (the rate limiter's summaries say how many events there were anyway).
void DaemonTelemetry::queue_sink(void* context, const char* line) {
  auto* self = static_cast<DaemonTelemetry*>(context);
  if (self->on_own_thread()) {
    log_line(LogLevel::kWarning, line);
    return;
  }
  self->lines_.push(
      [line](LogRecord& r) {
        r.level = LogLevel::kWarning;
        r.text = line;
      },
      HandoffWait::kNever);
  self->wake();
}

bool DaemonTelemetry::on_own_thread() const {
  return thread_id_.load() == std::this_thread::get_id();
}

void DaemonTelemetry::wake() { guard_.set_trigger_value(true); }

void DaemonTelemetry::write_lines() {
  while (lines_.pop(line_)) log_line(line_.level, line_.text.c_str());
  if (const std::uint64_t dropped = lines_.dropped(); dropped != reported_drops_) {
    log_printf(LogLevel::kWarning, "%s%llu log line(s) dropped: the log could not keep up",
               prefix_.c_str(), static_cast<unsigned long long>(dropped - reported_drops_));
    reported_drops_ = dropped;
  }
}

void DaemonTelemetry::run() {
  // At the loop's own niceness: a lower priority (nice 5, tried) let this thread be preempted
  // while it held Fast DDS's locks that the loop's writes need, and the loop lost more.
  thread_id_ = std::this_thread::get_id();
  std::int64_t next_second = monotonic_ns() + 1'000'000'000;
  while (!stop_) {
    const std::int64_t wait_ns = std::max<std::int64_t>(next_second - monotonic_ns(), 0);
    wait_set_.wait(active_, dds_duration_ns(wait_ns));
    guard_.set_trigger_value(false);
    const std::int64_t now = monotonic_ns();
    if (work_) work_(now);
    if (now >= next_second) {
      rejections_.tick(now);
      tick_fastdds_log(now);
      if (each_second_) each_second_(now);
      next_second = now + 1'000'000'000;
    }
    write_lines();
  }
  if (work_) work_(monotonic_ns());
}

}  // namespace hk::common
