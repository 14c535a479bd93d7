// SPDX-License-Identifier: Apache-2.0
#pragma once
// The plant's motor deadline in realtime mode (docs/design.md, "Failure behaviour"): without a
// motor frame for longer than the deadline, the motors go to the safe value (zero), once, and the
// plant says so; when frames return it resumes. Before the first motor frame the motors rest at
// the safe value and there is no deadline to miss (a plant started before its controller is not
// a fault). Pure: the clock is passed in; the caller applies the safe state on kWentSafe.

#include <cstdint>

namespace hk::plant {

class MotorWatchdog {
 public:
  enum class Event { kNone, kFirstFrame, kResumed, kWentSafe };

  explicit MotorWatchdog(std::int64_t deadline_ns) : deadline_ns_(deadline_ns) {}

  // One loop tick at `now_ns`; `got_frame`: a motor frame was applied in this tick.
  Event on_tick(bool got_frame, std::int64_t now_ns) {
    if (got_frame) {
      last_frame_ns_ = now_ns;
      if (!answered_) {
        answered_ = true;
        safe_ = false;
        return Event::kFirstFrame;
      }
      if (safe_) {
        safe_ = false;
        ++resumes_;
        return Event::kResumed;
      }
      return Event::kNone;
    }
    if (!safe_ && now_ns - last_frame_ns_ > deadline_ns_) {
      safe_ = true;
      ++deadline_misses_;
      return Event::kWentSafe;
    }
    return Event::kNone;
  }

  bool safe() const { return safe_; }
  std::uint64_t deadline_misses() const { return deadline_misses_; }
  std::uint64_t resumes() const { return resumes_; }

 private:
  std::int64_t deadline_ns_;
  std::int64_t last_frame_ns_ = 0;
  bool safe_ = true;  // at rest until the first motor frame
  bool answered_ = false;
  std::uint64_t deadline_misses_ = 0, resumes_ = 0;
};

}  // namespace hk::plant
