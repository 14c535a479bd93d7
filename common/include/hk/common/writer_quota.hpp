// SPDX-License-Identifier: Apache-2.0
#pragma once
// A rate limit per remote writer: a token bucket of `burst` requests that refills at `per_second`
// (for hk/params: a flood from one writer is dropped before it costs an answer, a status write
// or the loop's time, while another writer's requests still pass). At most kWriters writers are
// tracked; a writer seen when the table is full takes the slot of the one seen longest ago, whose
// bucket then starts full again (the table stays bounded whatever the number of writers).
// The clock is passed in (CLOCK_MONOTONIC ns). No allocation, not thread-safe.

#include <array>
#include <cstdint>

#include "hk/common/writer_pin.hpp"

namespace hk::common {

class WriterQuota {
 public:
  static constexpr int kWriters = 16;

  WriterQuota(double burst, double per_second) : burst_(burst), per_ns_(per_second * 1e-9) {}

  // Takes one token of `writer`'s bucket at `now_ns`; false (and counted) when it is empty.
  bool take(const WriterGuid& writer, std::int64_t now_ns);

  std::uint64_t refused() const { return refused_; }

 private:
  struct Bucket {
    WriterGuid writer{};
    double tokens = 0;
    std::int64_t last_ns = 0;
    bool used = false;
  };
  double burst_, per_ns_;
  std::array<Bucket, kWriters> buckets_{};
  std::uint64_t refused_ = 0;
};

}  // namespace hk::common
