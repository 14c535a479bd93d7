// SPDX-License-Identifier: Apache-2.0
#pragma once
// A rate limit per remote writer: a token bucket of `burst` requests that refills at `per_second`
// (for hk/params: a flood from one writer is dropped before it costs an answer, a status write
// or the loop's time). At most kWriters writers are tracked, each with its own bucket; a new
// writer takes the slot of one whose bucket has refilled to its burst (it is then no different
// from an untracked writer), and when no slot is free all further writers share one overflow
// bucket. So many writers (or one that keeps taking new GUIDs) get no more than kWriters bursts
// plus one shared rate, and the table stays bounded.
// The clock is passed in (CLOCK_MONOTONIC ns). No allocation, not thread-safe.

#include <array>
#include <cstdint>

#include "hk/common/writer_pin.hpp"

namespace hk::common {

class WriterQuota {
 public:
  static constexpr int kWriters = 16;

  WriterQuota(double burst, double per_second) : burst_(burst), per_ns_(per_second * 1e-9) {}
  // Preconditions: burst >= 1, per_second > 0.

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
  void refill(Bucket& bucket, std::int64_t now_ns) const;

  double burst_, per_ns_;
  std::array<Bucket, kWriters> buckets_{};
  Bucket overflow_{};  // made empty at its first use: it fills at the rate
  std::uint64_t refused_ = 0;
};

}  // namespace hk::common
