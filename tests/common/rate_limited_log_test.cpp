// SPDX-License-Identifier: Apache-2.0
#include "hk/common/rate_limited_log.hpp"

#include <catch2/catch.hpp>
#include <string>
#include <vector>

using hk::common::RateLimitedLog;

namespace {

void collect(void* context, const char* line) {
  static_cast<std::vector<std::string>*>(context)->push_back(line);
}

constexpr std::int64_t kSecond = 1'000'000'000;

}  // namespace

TEST_CASE("a flood is logged as a burst, then as one summary per interval", "[rate_limited_log]") {
  std::vector<std::string> lines;
  RateLimitedLog log("hk-test", RateLimitedLog::Settings{3, 10 * kSecond}, &collect, &lines);
  // 1000 events per second for 25 s.
  for (int i = 0; i < 25'000; ++i) {
    log.event(i * kSecond / 1000, "rejected sensor frame", "n = %d, expected 3", 6);
    log.tick(i * kSecond / 1000);
  }
  log.tick(30 * kSecond);
  REQUIRE(lines.size() == 3 + 3);  // the burst, then summaries at 10, 20 and 30 s
  CHECK(lines[0] == "hk-test: rejected sensor frame: n = 6, expected 3");
  CHECK(lines[2] ==
        "hk-test: rejected sensor frame: n = 6, expected 3 (further ones are counted and "
        "summarised)");
  CHECK(lines[3] ==
        "hk-test: rejected sensor frame: 9997 more in 10 s (10000 in all); last: n = 6, "
        "expected 3");
  CHECK(lines[4] ==
        "hk-test: rejected sensor frame: 10000 more in 10 s (20000 in all); last: n = 6, "
        "expected 3");
  CHECK(lines[5] ==
        "hk-test: rejected sensor frame: 5000 more in 10 s (25000 in all); last: n = 6, "
        "expected 3");
  CHECK(log.total("rejected sensor frame") == 25'000);
}

TEST_CASE("a fault that lasts for hours is never silent", "[rate_limited_log]") {
  std::vector<std::string> lines;
  RateLimitedLog log("p", RateLimitedLog::Settings{5, 10 * kSecond}, &collect, &lines);
  const std::int64_t hours = 3 * 3600;
  for (std::int64_t s = 0; s < hours; ++s) log.event(s * kSecond, "dimension mismatch", "n = 6");
  // Five at the start, then a summary every 10 s: nothing lost, nothing flooded.
  CHECK(lines.size() == 5 + (hours - 1) / 10);
  CHECK(log.total("dimension mismatch") == static_cast<std::uint64_t>(hours));
}

TEST_CASE("a kind quiet for an interval starts a new burst; kinds are kept apart",
          "[rate_limited_log]") {
  std::vector<std::string> lines;
  RateLimitedLog log("p", RateLimitedLog::Settings{2, 10 * kSecond}, &collect, &lines);
  log.event(0, "a", "first");
  log.event(1, "a", "second");
  log.event(2, "b", "other kind");
  REQUIRE(lines.size() == 3);
  log.tick(11 * kSecond);  // a had events in that interval: no reset yet
  log.tick(22 * kSecond);  // a quiet interval
  log.event(23 * kSecond, "a", "back");
  REQUIRE(lines.size() == 4);
  CHECK(lines.back() == "p: a: back");
}

TEST_CASE("more kinds than slots share the last one and are still counted", "[rate_limited_log]") {
  std::vector<std::string> lines;
  RateLimitedLog log("p", RateLimitedLog::Settings{1, kSecond}, &collect, &lines);
  static const char* names[] = {"k0", "k1",  "k2",  "k3",  "k4",  "k5",  "k6",  "k7",  "k8",
                                "k9", "k10", "k11", "k12", "k13", "k14", "k15", "k16", "k17"};
  for (const char* n : names) log.event(0, n, "x");
  CHECK(log.total("k0") == 1);
  CHECK(log.total("other") == 3);
  CHECK(lines.size() == 16);
}

TEST_CASE("one subject's flood never hides another subject's first events of the same kind",
          "[rate_limited_log]") {
  std::vector<std::string> lines;
  RateLimitedLog log("p", RateLimitedLog::Settings{2, 10 * kSecond, 3}, &collect, &lines);
  for (int i = 0; i < 100; ++i) log.event_of(i * kSecond / 100, 0, "rejected", "robot a %d", i);
  log.event_of(kSecond + 1, 2, "rejected", "robot c");
  log.event_of(kSecond + 2, 2, "rejected", "robot c again");
  log.event_of(kSecond + 3, 2, "rejected", "robot c, counted");
  REQUIRE(lines.size() == 4);
  CHECK(lines[0] == "p: rejected: robot a 0");
  CHECK(lines[2] == "p: rejected: robot c");
  CHECK(lines[3] == "p: rejected: robot c again (further ones are counted and summarised)");
  log.tick(10 * kSecond);
  REQUIRE(lines.size() == 5);
  CHECK(lines[4] == "p: rejected: 99 more from 2 in 10 s (103 in all); last: robot c, counted");
  CHECK(log.total("rejected") == 103);
  // Out of range: counted as subject 0, whose burst is spent until a quiet interval.
  log.event_of(11 * kSecond, 7, "rejected", "nobody");
  log.event_of(11 * kSecond, -1, "rejected", "nobody");
  CHECK(lines.size() == 5);
  CHECK(log.total("rejected") == 105);
}
