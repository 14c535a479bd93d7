// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <thread>
#include <vector>

#include "hk/common/handoff_queue.hpp"

using hk::common::HandoffQueue;
using hk::common::HandoffWait;

TEST_CASE("RecordsComeOutInTheOrderTheyWentIn", "[handoff_queue]") {
  HandoffQueue<int> q(3);
  for (int i = 0; i < 3; ++i) {
    CHECK(q.push([i](int& slot) { slot = i; }, HandoffWait::kNever));
  }
  int out = -1;
  REQUIRE(q.pop(out));
  CHECK(out == 0);
  CHECK(q.push([](int& slot) { slot = 3; }, HandoffWait::kNever));  // wraps around
  for (int expected = 1; expected <= 3; ++expected) {
    REQUIRE(q.pop(out));
    CHECK(out == expected);
  }
  CHECK_FALSE(q.pop(out));
  CHECK(q.dropped() == 0);
}

TEST_CASE("AFullQueueDropsAndCountsWithoutWaiting", "[handoff_queue]") {
  HandoffQueue<int> q(2);
  CHECK(q.push([](int& s) { s = 1; }, HandoffWait::kNever));
  CHECK(q.push([](int& s) { s = 2; }, HandoffWait::kNever));
  CHECK_FALSE(q.push([](int& s) { s = 3; }, HandoffWait::kNever));
  CHECK(q.dropped() == 1);
  CHECK(q.size() == 2);
}

TEST_CASE("WaitingForRoomLosesNothingBetweenThreads", "[handoff_queue]") {
  HandoffQueue<std::vector<double>> q(4, std::vector<double>(8));
  constexpr int kRecords = 20000;
  std::thread producer([&q] {
    for (int i = 0; i < kRecords; ++i) {
      q.push([i](std::vector<double>& slot) { slot.assign(8, i); }, HandoffWait::kForRoom);
    }
  });
  std::vector<double> out;
  int next = 0;
  while (next < kRecords) {
    if (q.pop(out)) {
      REQUIRE(out.size() == 8);
      REQUIRE(out[7] == next);
      ++next;
    }
  }
  producer.join();
  CHECK(q.dropped() == 0);
}

TEST_CASE("ClosingReleasesAProducerWaitingForRoom", "[handoff_queue]") {
  HandoffQueue<int> q(1);
  CHECK(q.push([](int& s) { s = 1; }, HandoffWait::kForRoom));
  bool pushed = true;
  std::thread producer([&] { pushed = q.push([](int& s) { s = 2; }, HandoffWait::kForRoom); });
  q.close();
  producer.join();
  CHECK_FALSE(pushed);
  CHECK(q.dropped() == 1);
}

TEST_CASE("SlotsAreReshapedWhenEmpty", "[handoff_queue]") {
  HandoffQueue<std::vector<double>> q(3);
  q.reshape([](std::vector<double>& s) { s.resize(6); });
  std::size_t seen = 0;
  q.push([&seen](std::vector<double>& s) { seen = s.size(); }, HandoffWait::kNever);
  CHECK(seen == 6);
}
