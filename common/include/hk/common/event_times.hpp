// SPDX-License-Identifier: Apache-2.0
#pragma once
// The wall-clock times (CLOCK_REALTIME ns) of a daemon's events of one kind (went to the safe
// state, learning frozen, resumed), for its --stats-json: the first kMax are kept, the rest
// counted. Real-time safe: no allocation, no lock (one writer thread; read after it has stopped).

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace hk::common {

class EventTimes {
 public:
  static constexpr std::size_t kMax = 16;

  void record(std::int64_t wall_ns) {
    if (count_ < kMax) times_[count_] = wall_ns;
    ++count_;
  }
  std::uint64_t count() const { return count_; }
  // The kept times in seconds since the epoch, in order.
  std::vector<double> seconds() const {
    std::vector<double> out;
    for (std::size_t i = 0; i < count_ && i < kMax; ++i) out.push_back(times_[i] * 1e-9);
    return out;
  }

 private:
  std::array<std::int64_t, kMax> times_{};
  std::uint64_t count_ = 0;
};

}  // namespace hk::common
