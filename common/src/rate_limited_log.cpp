// SPDX-License-Identifier: Apache-2.0
#include "hk/common/rate_limited_log.hpp"

#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "hk/common/library_log.hpp"

namespace hk::common {

void RateLimitedLog::library_sink(void*, const char* line) {
  library_log(LogLevel::kWarning, "%s", line);
}

RateLimitedLog::RateLimitedLog(std::string prefix, Settings settings, Sink sink, void* context)
    : prefix_(std::move(prefix)), settings_(settings), sink_(sink), context_(context) {}

RateLimitedLog::Kind* RateLimitedLog::find(const char* kind) {
  for (int i = 0; i < used_; ++i) {
    if (std::strncmp(kinds_[i].name, kind, sizeof kinds_[i].name - 1) == 0) return &kinds_[i];
  }
  if (used_ < kMaxKinds - 1) {
    Kind& k = kinds_[used_++];
    std::snprintf(k.name, sizeof k.name, "%s", kind);
    return &k;
  }
  Kind& other = kinds_[kMaxKinds - 1];
  if (used_ < kMaxKinds) {
    used_ = kMaxKinds;
    std::snprintf(other.name, sizeof other.name, "other");
  }
  return &other;
}

void RateLimitedLog::emit(const char* line) { sink_(context_, line); }

void RateLimitedLog::summarise(Kind& k, std::int64_t now_ns) {
  if (now_ns - k.interval_start_ns < settings_.summary_every_ns) return;
  if (k.unlogged > 0) {
    std::snprintf(line_, sizeof line_, "%s: %s: %llu more in %.0f s (%llu in all); last: %s",
                  prefix_.c_str(), k.name, static_cast<unsigned long long>(k.unlogged),
                  (now_ns - k.interval_start_ns) * 1e-9, static_cast<unsigned long long>(k.total),
                  k.last);
    emit(line_);
    k.unlogged = 0;
  }
  if (k.in_interval == 0) k.logged_in_burst = 0;  // a quiet interval: the next burst is logged
  k.in_interval = 0;
  k.interval_start_ns = now_ns;
}

void RateLimitedLog::event(std::int64_t now_ns, const char* kind, const char* format, ...) {
  std::lock_guard<std::mutex> lock(mutex_);
  Kind& k = *find(kind);
  if (k.total == 0) k.interval_start_ns = now_ns;
  summarise(k, now_ns);
  va_list args;
  va_start(args, format);
  std::vsnprintf(k.last, sizeof k.last, format, args);
  va_end(args);
  ++k.total;
  ++k.in_interval;
  if (k.logged_in_burst < settings_.burst) {
    ++k.logged_in_burst;
    const bool last_of_burst = k.logged_in_burst == settings_.burst;
    std::snprintf(line_, sizeof line_, "%s: %s: %s%s", prefix_.c_str(), k.name, k.last,
                  last_of_burst ? " (further ones are counted and summarised)" : "");
    emit(line_);
  } else {
    ++k.unlogged;
  }
}

void RateLimitedLog::tick(std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (int i = 0; i < used_; ++i) summarise(kinds_[i], now_ns);
}

std::uint64_t RateLimitedLog::total(const char* kind) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (int i = 0; i < used_; ++i) {
    if (std::strncmp(kinds_[i].name, kind, sizeof kinds_[i].name - 1) == 0) return kinds_[i].total;
  }
  return 0;
}

}  // namespace hk::common
