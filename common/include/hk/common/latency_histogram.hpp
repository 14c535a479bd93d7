// SPDX-License-Identifier: Apache-2.0
#pragma once
// Histogram of latencies (how late a loop woke after its deadline, or a round trip), fixed memory:
// 1 us bins up to 1 ms, 100 us bins up to 100 ms, one overflow bin. record() is real-time safe.

#include <array>
#include <cstdint>

namespace hk::common {

class LatencyHistogram {
 public:
  void record(std::int64_t latency_ns);

  std::uint64_t count() const { return count_; }
  std::int64_t max_ns() const { return max_ns_; }
  // The upper edge of the bin holding the p-th quantile, in microseconds (0 <= p <= 1); 0 when
  // empty. Exact to the bin width: 1 us below 1 ms, 100 us above.
  double quantile_us(double p) const;

 private:
  static constexpr int kFineBins = 1000;   // [0, 1000) us, 1 us wide
  static constexpr int kCoarseBins = 990;  // [1, 100) ms, 100 us wide
  static constexpr int kBins = kFineBins + kCoarseBins + 1;
  static int bin_of(std::int64_t latency_ns);
  static double upper_edge_us(int bin);

  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

}  // namespace hk::common
