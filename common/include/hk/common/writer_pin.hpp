// SPDX-License-Identifier: Apache-2.0
#pragma once
// One writer per role and robot: a controller follows its plant's writer, a plant its
// controller's. The first writer that sends a valid sample is pinned; valid samples of the same
// robot from any other writer are foreign (ignored and counted by the caller) while the pin holds.
// The pin is released when the pinned writer goes away (unmatched or liveliness lost: call
// writer_gone()), when it has sent nothing for `release_after_ns` (a plant killed with -9 is not
// reported gone before its lease ends), or on release() (an operator re-initialises). So a
// spoofed sample cannot take over a robot whose writer is alive, and a restarted plant is
// followed. Up to kMaxTracked other writers are remembered, so duplicates can be reported.
// No DDS here: a writer is its 16-byte GUID. Not thread-safe (the caller holds a lock).

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace hk::common {

using WriterGuid = std::array<std::uint8_t, 16>;

// "01.0f.2a.3c.4d.5e.6f.70.81.92.a3.b4|0.0.1.3" (prefix | entity id), as Fast DDS prints GUIDs.
std::string guid_text(const WriterGuid& guid);

// Whether two writers belong to one participant (the same 12-byte GUID prefix): a daemon's
// writers on other topics are known by the prefix of the writer pinned on one.
inline bool same_participant(const WriterGuid& a, const WriterGuid& b) {
  return std::equal(a.begin(), a.begin() + 12, b.begin());
}
// The same into `out` (at least kGuidTextSize bytes), without allocating.
inline constexpr std::size_t kGuidTextSize = 64;
void format_guid(const WriterGuid& guid, char* out);

class WriterPin {
 public:
  static constexpr int kMaxTracked = 8;

  enum class Verdict {
    kPinnedNow,  // this writer has just been pinned (the first, or after a release)
    kPinned,     // from the pinned writer
    kForeign,    // from another writer while the pin holds
  };

  explicit WriterPin(std::int64_t release_after_ns) : release_after_ns_(release_after_ns) {}

  // A valid sample of the robot from `writer`, received at `now_ns` (CLOCK_MONOTONIC).
  Verdict offer(const WriterGuid& writer, std::int64_t now_ns);
  // The writer left (unmatched, liveliness lost): releases the pin if it was the pinned one.
  void writer_gone(const WriterGuid& writer);
  void release() { pinned_ = false; }

  bool pinned() const { return pinned_; }
  const WriterGuid& writer() const { return writer_; }
  // Other writers that sent valid samples while a pin held, and are not known to be gone
  // (at most kMaxTracked are remembered; more are counted in the last one).
  int foreign_writers() const { return tracked_; }
  const WriterGuid& foreign_writer(int i) const { return others_[i]; }
  std::uint64_t releases() const { return releases_; }

 private:
  std::int64_t release_after_ns_;
  bool pinned_ = false;
  WriterGuid writer_{};
  std::int64_t last_ns_ = 0;
  std::array<WriterGuid, kMaxTracked> others_{};
  int tracked_ = 0;
  std::uint64_t releases_ = 0;
};

}  // namespace hk::common
