// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include "hk/plant/motor_watchdog.hpp"

using hk::plant::MotorWatchdog;
using Event = MotorWatchdog::Event;

TEST_CASE("BeforeTheFirstMotorFrameThereIsNoDeadlineToMiss", "[motor_watchdog]") {
  MotorWatchdog w(100);
  CHECK(w.on_tick(false, 0) == Event::kNone);
  CHECK(w.on_tick(false, 10'000) == Event::kNone);
  CHECK(w.safe());
  CHECK(w.deadline_misses() == 0);
  CHECK(w.on_tick(true, 10'010) == Event::kFirstFrame);
  CHECK_FALSE(w.safe());
}

TEST_CASE("AMissedDeadlineGoesSafeOnceAndFramesBringItBack", "[motor_watchdog]") {
  MotorWatchdog w(100);
  w.on_tick(true, 0);
  CHECK(w.on_tick(false, 100) == Event::kNone);  // at the deadline: not yet
  CHECK(w.on_tick(false, 101) == Event::kWentSafe);
  CHECK(w.safe());
  CHECK(w.on_tick(false, 500) == Event::kNone);  // said once
  CHECK(w.deadline_misses() == 1);
  CHECK(w.on_tick(true, 600) == Event::kResumed);
  CHECK_FALSE(w.safe());
  CHECK(w.resumes() == 1);
  CHECK(w.on_tick(true, 610) == Event::kNone);
}
