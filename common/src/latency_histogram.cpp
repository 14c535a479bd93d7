// SPDX-License-Identifier: Apache-2.0
#include "hk/common/latency_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace hk::common {

int LatencyHistogram::bin_of(std::int64_t latency_ns) {
  const std::int64_t us = std::max<std::int64_t>(0, latency_ns) / 1000;
  if (us < kFineBins) return static_cast<int>(us);
  const std::int64_t coarse = (us - kFineBins) / 100;
  if (coarse < kCoarseBins) return kFineBins + static_cast<int>(coarse);
  return kBins - 1;
}

double LatencyHistogram::upper_edge_us(int bin) {
  if (bin < kFineBins) return bin + 1.0;
  if (bin < kBins - 1) return kFineBins + (bin - kFineBins + 1) * 100.0;
  return INFINITY;
}

void LatencyHistogram::record(std::int64_t latency_ns) {
  ++bins_[static_cast<std::size_t>(bin_of(latency_ns))];
  ++count_;
  max_ns_ = std::max(max_ns_, latency_ns);
}

double LatencyHistogram::quantile_us(double p) const {
  if (count_ == 0) return 0.0;
  const double clamped = std::min(1.0, std::max(0.0, p));
  const auto rank = static_cast<std::uint64_t>(std::ceil(clamped * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (int bin = 0; bin < kBins; ++bin) {
    seen += bins_[static_cast<std::size_t>(bin)];
    if (seen >= std::max<std::uint64_t>(rank, 1)) return upper_edge_us(bin);
  }
  return upper_edge_us(kBins - 1);
}

}  // namespace hk::common
