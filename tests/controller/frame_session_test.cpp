// SPDX-License-Identifier: Apache-2.0
#include "hk/controller/frame_session.hpp"

#include <catch2/catch.hpp>

using hk::controller::FrameSession;
using Action = FrameSession::Action;
using Event = FrameSession::Event;

namespace {

constexpr std::int64_t kMs = 1'000'000;

// Frames 0..count-1, one every 20 ms from `t0`, each stepped and answered.
void run_frames(FrameSession& s, std::uint64_t first, int count, std::int64_t t0) {
  for (int k = 0; k < count; ++k) {
    const auto d = s.on_frame(first + k, t0 + k * 20 * kMs);
    REQUIRE(d.action == Action::kStep);
    s.answered(first + k);
  }
}

}  // namespace

TEST_CASE("a repeated frame is answered without learning", "[frame_session]") {
  FrameSession s(100 * kMs);
  s.start(0);
  run_frames(s, 0, 5, 0);
  const auto d = s.on_frame(4, 100 * kMs);  // the plant re-sent frame 4 (its answer was lost)
  CHECK(d.action == Action::kRepeat);
  CHECK_FALSE(d.forget_previous_step);
  CHECK(s.repeats() == 1);
  CHECK(s.on_frame(5, 110 * kMs).action == Action::kStep);
}

TEST_CASE("the first frame is stepped, whatever its seq", "[frame_session]") {
  FrameSession s(100 * kMs);
  s.start(0);
  const auto d = s.on_frame(0, 5 * kMs);
  CHECK(d.action == Action::kStep);
  CHECK(d.event == Event::kNone);
  CHECK_FALSE(d.forget_previous_step);
}

TEST_CASE("a seq going back is a restarted plant: not learnt across", "[frame_session]") {
  FrameSession s(100 * kMs);
  s.start(0);
  run_frames(s, 0, 50, 0);
  const auto d = s.on_frame(0, 1000 * kMs);
  CHECK(d.action == Action::kStep);
  CHECK(d.event == Event::kPlantRestarted);
  CHECK(d.forget_previous_step);
  s.answered(0);
  CHECK(s.on_frame(1, 1020 * kMs).event == Event::kNone);
}

TEST_CASE("a sensor gap freezes learning, the next frame resumes it", "[frame_session]") {
  FrameSession s(100 * kMs);
  s.start(0);
  run_frames(s, 0, 10, 0);  // the last at 180 ms
  CHECK_FALSE(s.check_deadline(250 * kMs));
  CHECK(s.check_deadline(281 * kMs));
  CHECK(s.frozen());
  CHECK_FALSE(s.check_deadline(400 * kMs));  // frozen once: one deadline miss
  CHECK(s.deadline_misses() == 1);
  const auto d = s.on_frame(10, 900 * kMs);
  CHECK(d.action == Action::kStep);
  CHECK(d.event == Event::kResumed);
  CHECK(d.forget_previous_step);  // x of frame 9 is not paired with y of frame 10
  CHECK_FALSE(s.frozen());
}

TEST_CASE("no deadline before the first frame", "[frame_session]") {
  FrameSession s(100 * kMs);
  s.start(0);
  CHECK_FALSE(s.check_deadline(10'000 * kMs));
  CHECK_FALSE(s.frozen());
  CHECK(s.deadline_misses() == 0);
  CHECK(s.idle_for(5.0, 10'000 * kMs));  // --idle-exit still counts from the start
  CHECK_FALSE(s.idle_for(20.0, 10'000 * kMs));
}

TEST_CASE("a plant restart during a gap is reported as the restart", "[frame_session]") {
  FrameSession s(100 * kMs);
  s.start(0);
  run_frames(s, 0, 10, 0);
  REQUIRE(s.check_deadline(1000 * kMs));
  const auto d = s.on_frame(0, 2000 * kMs);
  CHECK(d.event == Event::kPlantRestarted);
  CHECK(d.forget_previous_step);
  CHECK_FALSE(s.frozen());
}

TEST_CASE("after a reset the next frame is a first frame", "[frame_session]") {
  FrameSession s(100 * kMs);
  s.start(0);
  run_frames(s, 0, 10, 0);
  s.reset();
  CHECK_FALSE(s.seen_frame());
  CHECK_FALSE(s.has_answer());
  const auto d = s.on_frame(9, 300 * kMs);  // the same seq again: not a repeat now
  CHECK(d.action == Action::kStep);
  CHECK(d.event == Event::kNone);
}

TEST_CASE("AWaitingLoopKnowsWhenTheDeadlineComes", "[frame_session]") {
  hk::controller::FrameSession session(1000);
  session.start(0);
  CHECK(session.next_deadline_ns() == INT64_MAX);  // no frame yet: nothing to miss
  session.on_frame(0, 500);
  CHECK(session.next_deadline_ns() == 1501);
  CHECK_FALSE(session.check_deadline(1500));
  CHECK(session.check_deadline(session.next_deadline_ns()));
  CHECK(session.next_deadline_ns() == INT64_MAX);  // frozen: nothing more to miss
}
