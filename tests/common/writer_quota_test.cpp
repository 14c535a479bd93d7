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

TEST_CASE("ThousandsOfWritersKeepTheTableBounded", "[writer_quota]") {
  hk::common::WriterQuota quota(4, 1);
  // Each new writer takes the slot of the one seen longest ago, with a full bucket: a writer
  // that changes its GUID gets a burst each time, but the table never grows.
  for (int k = 0; k < 5000; ++k) CHECK(quota.take(guid(k), k));
  // A writer that stays keeps its own bucket among the others.
  for (int k = 0; k < 4; ++k) CHECK(quota.take(guid(7000), 10'000));
  CHECK_FALSE(quota.take(guid(7000), 10'000));
}
