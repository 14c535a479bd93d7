// SPDX-License-Identifier: Apache-2.0
// Behaviour of the fixed-rate loop. No assertion depends on the machine being fast: absolute
// deadlines give lower bounds on elapsed time, and overruns are forced by a body that sleeps
// several periods.
#include <catch2/catch.hpp>

#include <time.h>

#include <initializer_list>

#include "hk/common/fixed_rate_loop.hpp"

using hk::common::FixedRateLoop;

namespace {

void sleep_ns(std::int64_t ns) {
  timespec t{};
  t.tv_sec = static_cast<time_t>(ns / 1000000000);
  t.tv_nsec = static_cast<long>(ns % 1000000000);
  nanosleep(&t, nullptr);
}

}  // namespace

TEST_CASE("LoopNeverWakesBeforeItsDeadlines", "[loop]") {
  const std::int64_t start = hk::common::monotonic_ns();
  FixedRateLoop loop(200.0);
  CHECK(loop.period_ns() == 5000000);
  for (int i = 0; i < 20; ++i) loop.wait_next();
  const std::int64_t elapsed = hk::common::monotonic_ns() - start;
  CHECK(elapsed >= 20 * loop.period_ns());
  CHECK(loop.stats().ticks == 20);
  CHECK(loop.stats().wakeup.count() == 20);
  CHECK(loop.stats().wakeup.max_ns() >= 0);
}

TEST_CASE("SlowBodyIsCountedAsOverrunAndMissedPeriodsAreSkipped", "[loop]") {
  FixedRateLoop loop(100.0);  // 10 ms
  const std::int64_t grid = loop.next_deadline_ns();
  loop.wait_next();
  sleep_ns(35000000);  // 3.5 periods of work
  loop.wait_next();    // returns at once: the deadline passed long ago
  const std::int64_t resumed = hk::common::monotonic_ns();
  CHECK(loop.stats().overruns >= 1);
  CHECK(loop.stats().skipped_periods >= 2);
  // The next deadline is ahead of us (no burst of back-to-back steps) and still on the grid of
  // the original schedule (no drift).
  // (The body ended at least 3.5 periods after the first deadline, so the next one is the 4th or
  // later.)
  const std::int64_t next = loop.next_deadline_ns();
  CHECK(next >= grid + 4 * loop.period_ns());
  CHECK(next - resumed <= loop.period_ns());
  CHECK((next - grid) % loop.period_ns() == 0);
  loop.wait_next();
  CHECK(hk::common::monotonic_ns() >= next);
  CHECK(loop.stats().ticks == 3);
}

TEST_CASE("RephaseMovesTheDeadlinesOntoTheAnchorsGrid", "[loop]") {
  FixedRateLoop loop(100.0);
  const std::int64_t period = loop.period_ns();
  for (const std::int64_t offset : std::initializer_list<std::int64_t>{
           -3 * period - 3'000'000, -1, 0, 2'500'000, 5 * period + 7}) {
    INFO("anchor at now + " << offset << " ns");
    const std::int64_t before = hk::common::monotonic_ns();
    const std::int64_t anchor = before + offset;
    loop.rephase(anchor);
    const std::int64_t next = loop.next_deadline_ns();
    CHECK((next - anchor) % period == 0);
    CHECK(next > before);
    CHECK(next - hk::common::monotonic_ns() <= period);  // the first one after now
    loop.wait_next();
    loop.wait_next();
    CHECK((loop.next_deadline_ns() - anchor) % period == 0);
  }
}

TEST_CASE("LoopRateIsValidated", "[loop]") {
  CHECK_THROWS_WITH(FixedRateLoop(0.0), Catch::Contains("loop rate"));
  CHECK_THROWS(FixedRateLoop(-5.0));
  CHECK_THROWS(FixedRateLoop(1e6));
  CHECK_NOTHROW(FixedRateLoop(1000.0));
}

TEST_CASE("LatencyHistogramQuantilesFollowTheSamples", "[loop]") {
  hk::common::LatencyHistogram h;
  CHECK(h.quantile_us(0.5) == 0.0);
  for (int i = 0; i < 98; ++i) h.record(20500);  // 20.5 us
  h.record(150000);                              // 150 us
  h.record(2500000);                             // 2.5 ms
  CHECK(h.count() == 100);
  CHECK(h.quantile_us(0.5) == 21.0);
  CHECK(h.quantile_us(0.99) == 151.0);
  CHECK(h.quantile_us(1.0) == 2600.0);
  CHECK(h.max_ns() == 2500000);
  h.record(-100);  // a clock quirk never breaks it
  CHECK(h.quantile_us(0.0) == 1.0);
}

TEST_CASE("RealtimeRequestSaysWhatItGot", "[loop]") {
  // Memory locking is left out here: under AddressSanitizer it would try to lock the shadow map.
  const auto setup = hk::common::request_realtime(10, false);
  CHECK_FALSE(setup.message.empty());
  CHECK(setup.message.find(setup.fifo ? "SCHED_FIFO priority 10" : "no SCHED_FIFO") !=
        std::string::npos);
  CHECK_FALSE(setup.memory_locked);
  CHECK(setup.message.find("memory not locked (not requested)") != std::string::npos);
  // Leave the test process as it was.
  sched_param normal{};
  sched_setscheduler(0, SCHED_OTHER, &normal);
}
