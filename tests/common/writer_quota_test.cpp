// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include "hk/common/writer_quota.hpp"

namespace {

hk::common::WriterGuid guid(int k) {
  hk::common::WriterGuid g{};
  g[0] = static_cast<std::uint8_t>(k);
  g[1] = static_cast<std::uint8_t>(k >> 8);
  return g;
}

constexpr std::int64_t kSecond = 1'000'000'000;

}  // namespace

TEST_CASE("AWriterGetsItsBurstThenItsRate", "[writer_quota]") {
  hk::common::WriterQuota quota(64, 16);
  int passed = 0;
  for (int k = 0; k < 4000; ++k) passed += quota.take(guid(1), 0) ? 1 : 0;
  CHECK(passed == 64);
  CHECK(quota.refused() == 4000 - 64);
  // A second later 16 more.
  passed = 0;
  for (int k = 0; k < 100; ++k) passed += quota.take(guid(1), kSecond) ? 1 : 0;
  CHECK(passed == 16);
  // Idle for a minute: the bucket is full again, not fuller.
  passed = 0;
  for (int k = 0; k < 100; ++k) passed += quota.take(guid(1), 61 * kSecond) ? 1 : 0;
  CHECK(passed == 64);
}

TEST_CASE("OneWritersFloodLeavesAnotherWritersRequestsThrough", "[writer_quota]") {
  hk::common::WriterQuota quota(64, 16);
  for (int k = 0; k < 1000; ++k) quota.take(guid(1), k * 1000);
  for (int k = 0; k < 32; ++k) CHECK(quota.take(guid(2), 2'000'000));
}

TEST_CASE("WritersThatRotateTheirGuidsShareOneRateOnceTheTableIsBusy", "[writer_quota]") {
  hk::common::WriterQuota quota(64, 16);
  // 17 writers (or one taking new GUIDs) round-robin, 4000 requests within a second: the 16
  // tracked get their bursts, the rest share the overflow bucket, which starts empty.
  // The clock is CLOCK_MONOTONIC: far from 0 (the overflow bucket must not start full).
  const std::int64_t t0 = 1000 * kSecond;
  int passed = 0;
  for (int k = 0; k < 4000; ++k) passed += quota.take(guid(k % 17), t0 + k * 250'000) ? 1 : 0;
  CHECK(passed <= 16 * (64 + 16) + 16 + 1);  // not 4000
  passed = 0;
  for (int k = 0; k < 4000; ++k) {
    passed += quota.take(guid(100 + k), t0 + kSecond + k * 250'000) ? 1 : 0;
  }
  CHECK(passed <= 16 + 16);  // new GUIDs: no slot has refilled, so only the shared rate
}

TEST_CASE("ARefilledSlotIsReusedSoQuietWritersDoNotFillTheTable", "[writer_quota]") {
  hk::common::WriterQuota quota(4, 1);
  // One request each from 5000 writers, 10 s apart: every bucket is full again by the next one,
  // so each new writer gets a slot and its burst.
  for (int k = 0; k < 5000; ++k) CHECK(quota.take(guid(k), k * 10 * kSecond));
  CHECK(quota.refused() == 0);
}
