// SPDX-License-Identifier: Apache-2.0
#include "hk/controller/frame_session.hpp"

namespace hk::controller {

FrameSession::Decision FrameSession::on_frame(std::uint64_t seq, std::int64_t now_ns) {
  Decision d;
  last_frame_ns_ = now_ns;
  seen_frame_ = true;
  if (have_last_ && seq == last_seq_) {
    ++repeats_;
    d.action = Action::kRepeat;
    return d;
  }
  if (have_last_ && seq < last_seq_) {
    d.event = Event::kPlantRestarted;
    d.forget_previous_step = true;
  }
  if (frozen_) {
    frozen_ = false;
    if (d.event == Event::kNone) d.event = Event::kResumed;
    d.forget_previous_step = true;
  }
  return d;
}

void FrameSession::answered(std::uint64_t seq) {
  have_last_ = true;
  last_seq_ = seq;
}

bool FrameSession::check_deadline(std::int64_t now_ns) {
  if (frozen_ || !seen_frame_ || now_ns - last_frame_ns_ <= deadline_ns_) return false;
  frozen_ = true;
  ++deadline_misses_;
  return true;
}

void FrameSession::reset() {
  have_last_ = false;
  seen_frame_ = false;
  frozen_ = false;
}

}  // namespace hk::controller
