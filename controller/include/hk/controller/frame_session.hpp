// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the controller does with each admitted sensor frame of its robot, and when it must stop
// learning (docs/design.md, failure behaviour: "Controller without sensors: it stops learning
// (never learns from stale data), keeps its state, resumes"; and "on a wait timeout the plant
// re-publishes frame k, and the controller answers a seq it has already seen from its last answer,
// without learning twice"):
//   - a frame with the seq of the last answered one is a repeat: answer it again, do not step;
//   - a seq lower than the last answered one is a restarted plant: step, but forget the previous
//     step first (Eq. 8 would pair x of the old plant with y sent to the new one);
//   - no frame for longer than the sensor deadline freezes learning (counted as a deadline miss);
//     the next frame resumes it, again forgetting the previous step. There is no deadline before
//     the first frame: a controller started before its plant is not a fault.
// The clock is passed in (CLOCK_MONOTONIC nanoseconds). No DDS, no allocation, not thread-safe.

#include <cstdint>

namespace hk::controller {

class FrameSession {
 public:
  enum class Action {
    kStep,    // learn from the frame and answer it
    kRepeat,  // answer it with the last answer, without learning
  };
  enum class Event {
    kNone,
    kPlantRestarted,  // seq went back
    kResumed,         // frames are back after the deadline froze learning
  };
  struct Decision {
    Action action = Action::kStep;
    Event event = Event::kNone;
    bool forget_previous_step = false;  // call HomeokineticController::forget_previous_step()
  };

  explicit FrameSession(std::int64_t sensor_deadline_ns) : deadline_ns_(sensor_deadline_ns) {}

  // The session starts at `now_ns` (--idle-exit counts from here until the first frame).
  void start(std::int64_t now_ns) { last_frame_ns_ = now_ns; }

  // An admitted frame with `seq` arrived at `now_ns`.
  Decision on_frame(std::uint64_t seq, std::int64_t now_ns);
  // The frame `seq` was stepped and answered.
  void answered(std::uint64_t seq);
  // A pass of the loop at `now_ns`: true when learning has just frozen (the deadline passed).
  bool check_deadline(std::int64_t now_ns);
  // When check_deadline() would next turn true if no frame came (INT64_MAX: it cannot now),
  // so that a waiting loop wakes for it.
  std::int64_t next_deadline_ns() const {
    if (frozen_ || !seen_frame_) return INT64_MAX;
    return last_frame_ns_ + deadline_ns_ + 1;
  }
  // The last frame (or the start) in CLOCK_MONOTONIC nanoseconds.
  std::int64_t last_frame_ns() const { return last_frame_ns_; }
  // Nothing arrived for `seconds` (from the start, or the last frame).
  bool idle_for(double seconds, std::int64_t now_ns) const {
    return (now_ns - last_frame_ns_) * 1e-9 > seconds;
  }
  // Re-initialised by an operator: the next frame is a first frame.
  void reset();

  bool frozen() const { return frozen_; }
  bool seen_frame() const { return seen_frame_; }
  bool has_answer() const { return have_last_; }
  std::uint64_t last_seq() const { return last_seq_; }
  std::uint64_t repeats() const { return repeats_; }
  std::uint64_t deadline_misses() const { return deadline_misses_; }

 private:
  std::int64_t deadline_ns_;
  std::int64_t last_frame_ns_ = 0;
  std::uint64_t last_seq_ = 0;
  bool have_last_ = false;
  bool seen_frame_ = false;
  bool frozen_ = false;
  std::uint64_t repeats_ = 0, deadline_misses_ = 0;
};

}  // namespace hk::controller
