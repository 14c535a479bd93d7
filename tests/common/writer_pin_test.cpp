// SPDX-License-Identifier: Apache-2.0
#include "hk/common/writer_pin.hpp"

#include <catch2/catch.hpp>

using hk::common::WriterGuid;
using hk::common::WriterPin;
using Verdict = WriterPin::Verdict;

namespace {

WriterGuid guid(std::uint8_t k) {
  WriterGuid g{};
  g[0] = 1;
  g[15] = k;
  return g;
}

constexpr std::int64_t kMs = 1'000'000;

}  // namespace

TEST_CASE("the first writer is pinned and others are foreign while it lives", "[writer_pin]") {
  WriterPin pin(100 * kMs);
  CHECK_FALSE(pin.pinned());
  CHECK(pin.offer(guid(1), 0) == Verdict::kPinnedNow);
  for (int k = 1; k < 1000; ++k) {
    REQUIRE(pin.offer(guid(2), k * kMs / 10) == Verdict::kForeign);  // a spoofer at 10 kHz
    if (k % 200 == 0) REQUIRE(pin.offer(guid(1), k * kMs / 10) == Verdict::kPinned);  // 50 Hz
  }
  CHECK(pin.writer() == guid(1));
  CHECK(pin.foreign_writers() == 1);
  CHECK(pin.foreign_writer(0) == guid(2));
}

TEST_CASE("a writer that leaves or falls silent releases the pin", "[writer_pin]") {
  WriterPin pin(100 * kMs);
  pin.offer(guid(1), 0);
  pin.writer_gone(guid(2));  // not the pinned one: nothing changes
  CHECK(pin.offer(guid(2), 10 * kMs) == Verdict::kForeign);
  pin.writer_gone(guid(1));  // the plant stopped cleanly
  CHECK(pin.offer(guid(3), 20 * kMs) == Verdict::kPinnedNow);
  CHECK(pin.offer(guid(3), 60 * kMs) == Verdict::kPinned);
  // killed with -9: nothing says so, but it sends nothing for longer than 100 ms
  CHECK(pin.offer(guid(4), 150 * kMs) == Verdict::kForeign);
  CHECK(pin.offer(guid(4), 161 * kMs) == Verdict::kPinnedNow);
  CHECK(pin.releases() == 2);
  pin.release();
  CHECK_FALSE(pin.pinned());
  CHECK(pin.offer(guid(5), 170 * kMs) == Verdict::kPinnedNow);
}

TEST_CASE("other writers are remembered up to a bound", "[writer_pin]") {
  WriterPin pin(kMs);
  pin.offer(guid(0), 0);
  for (std::uint8_t k = 1; k < 100; ++k) pin.offer(guid(k), 0);
  CHECK(pin.foreign_writers() == WriterPin::kMaxTracked);
  pin.writer_gone(guid(1));
  CHECK(pin.foreign_writers() == WriterPin::kMaxTracked - 1);
  CHECK(hk::common::guid_text(guid(7)) == "01.00.00.00.00.00.00.00.00.00.00.00|0.0.0.7");
}
