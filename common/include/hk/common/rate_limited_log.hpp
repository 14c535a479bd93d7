// SPDX-License-Identifier: Apache-2.0
#pragma once
// A log that neither floods nor goes silent. Events are grouped by kind (a string literal such as
// "rejected sensor frame"). The first `burst` events of a kind are logged in full; after that they
// are only counted, and every `summary_every_ns` one line per kind says how many came and what the
// last one was:
//   hk-controller: rob: rejected sensor frame: 917 more in 10 s (1022 in all); last: n = 6,
//   expected 3
// A kind that stays quiet for a whole interval starts a new burst. At most kMaxKinds kinds are kept
// apart; further kinds share the last slot ("other").
// Subjects (a fleet's robots, Settings::subjects of them): event_of(subject) keeps the burst of
// each (kind, subject) apart, so one robot's flood of a kind never hides the first events of the
// same kind for another robot; the summary stays one line per kind and says how many subjects
// were counted in it. Thread-safe (one mutex); no allocation after construction (fixed line
// buffers, the subjects' burst tables sized there). Times are CLOCK_MONOTONIC nanoseconds, passed
// in.

#include <cstdarg>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace hk::common {

struct RateLimitedLogSettings {
  int burst = 5;                                   // events of a kind logged in full
  std::int64_t summary_every_ns = 10'000'000'000;  // then one summary line per interval
  int subjects = 1;                                // bursts kept apart per subject (event_of)
};

class RateLimitedLog {
 public:
  // Receives each finished line, without a newline.
  using Sink = void (*)(void* context, const char* line);
  // The default: warnings through library_log.hpp (stderr, or the daemon's log).
  static void library_sink(void* context, const char* line);

  using Settings = RateLimitedLogSettings;
  static constexpr int kMaxKinds = 16;
  static constexpr int kLineMax = 512;

  explicit RateLimitedLog(std::string prefix, Settings settings = Settings{},
                          Sink sink = &library_sink, void* context = nullptr);

  // Counts one event of `kind` (the pointer's text is the key: pass literals) and logs its
  // printf-formatted detail if it is within the burst. Emits due summaries first.
  void event(std::int64_t now_ns, const char* kind, const char* format, ...)
      __attribute__((format(printf, 4, 5)));
  // The same for one subject, 0 <= subject < Settings::subjects (else it counts as subject 0):
  // its burst of `kind` is its own.
  void event_of(std::int64_t now_ns, int subject, const char* kind, const char* format, ...)
      __attribute__((format(printf, 5, 6)));
  // Emits the summaries that are due; call regularly (every daemon tick or second).
  void tick(std::int64_t now_ns);
  // Events of `kind` so far (0 for a kind never seen).
  std::uint64_t total(const char* kind) const;

 private:
  struct Kind {
    char name[64] = {};
    std::uint64_t total = 0;
    std::uint64_t unlogged = 0;  // counted, not yet in a line
    int unlogged_subjects = 0;   // subjects among them
    std::int64_t interval_start_ns = 0;
    char last[kLineMax] = {};
  };
  // What one subject did with one kind in the current interval.
  struct Burst {
    int logged = 0;
    bool in_interval = false;
    bool unlogged = false;
  };
  Kind* find(const char* kind);
  Burst* bursts(const Kind& k) {
    return &bursts_[static_cast<std::size_t>(&k - kinds_) * subjects_];
  }
  void summarise(Kind& k, std::int64_t now_ns);
  void vevent(std::int64_t now_ns, int subject, const char* kind, const char* format, va_list args);
  void emit(const char* line);

  std::string prefix_;
  Settings settings_;
  std::size_t subjects_;
  std::vector<Burst> bursts_;  // kMaxKinds x subjects_
  Sink sink_;
  void* context_;
  mutable std::mutex mutex_;
  Kind kinds_[kMaxKinds];
  int used_ = 0;
  char line_[kLineMax + 256] = {};
};

}  // namespace hk::common
