// SPDX-License-Identifier: Apache-2.0
#include "hk/common/rate_limited_log.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "hk/common/library_log.hpp"

namespace hk::common {

void RateLimitedLog::library_sink(void*, const char* line) {
  library_log(LogLevel::kWarning, "%s", line);
}

RateLimitedLog::RateLimitedLog(std::string prefix, Settings settings, Sink sink, void* context)
    : prefix_(std::move(prefix)),
      settings_(settings),
      subjects_(static_cast<std::size_t>(std::max(settings.subjects, 1))),
      bursts_(kMaxKinds * subjects_),
      sink_(sink),
      context_(context) {}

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
    char subjects[48] = "";
    if (subjects_ > 1) std::snprintf(subjects, sizeof subjects, " from %d", k.unlogged_subjects);
    std::snprintf(line_, sizeof line_, "%s: %s: %llu more%s in %.0f s (%llu in all); last: %s",
                  prefix_.c_str(), k.name, static_cast<unsigned long long>(k.unlogged), subjects,
                  (now_ns - k.interval_start_ns) * 1e-9, static_cast<unsigned long long>(k.total),
                  k.last);
    emit(line_);
    k.unlogged = 0;
    k.unlogged_subjects = 0;
  }
  Burst* b = bursts(k);
  for (std::size_t i = 0; i < subjects_; ++i) {
    if (!b[i].in_interval) b[i].logged = 0;  // a quiet interval: the next burst is logged
    b[i].in_interval = b[i].unlogged = false;
  }
  k.interval_start_ns = now_ns;
}

void RateLimitedLog::event(std::int64_t now_ns, const char* kind, const char* format, ...) {
  va_list args;
  va_start(args, format);
  vevent(now_ns, 0, kind, format, args);
  va_end(args);
}

void RateLimitedLog::event_of(std::int64_t now_ns, int subject, const char* kind,
                              const char* format, ...) {
  va_list args;
  va_start(args, format);
  vevent(now_ns, subject, kind, format, args);
  va_end(args);
}

void RateLimitedLog::vevent(std::int64_t now_ns, int subject, const char* kind, const char* format,
                            va_list args) {
  const std::size_t who = subject >= 0 && static_cast<std::size_t>(subject) < subjects_
                              ? static_cast<std::size_t>(subject)
                              : 0;
  std::lock_guard<std::mutex> lock(mutex_);
  Kind& k = *find(kind);
  if (k.total == 0) k.interval_start_ns = now_ns;
  summarise(k, now_ns);
  std::vsnprintf(k.last, sizeof k.last, format, args);
  ++k.total;
  Burst& b = bursts(k)[who];
  b.in_interval = true;
  if (b.logged < settings_.burst) {
    ++b.logged;
    const bool last_of_burst = b.logged == settings_.burst;
    std::snprintf(line_, sizeof line_, "%s: %s: %s%s", prefix_.c_str(), k.name, k.last,
                  last_of_burst ? " (further ones are counted and summarised)" : "");
    emit(line_);
  } else {
    ++k.unlogged;
    if (!b.unlogged) ++k.unlogged_subjects;
    b.unlogged = true;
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
