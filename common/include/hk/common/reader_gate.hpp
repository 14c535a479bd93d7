// SPDX-License-Identifier: Apache-2.0
#pragma once
// --wait-readers: a daemon sends nothing on a topic until `wanted` readers are matched and have
// been for `settle_ns` (a best-effort sample sent before a new reader is ready for it is lost to
// it; DdsParticipant::reader_settle_time() gives the settle time). Once open, the gate stays open.
// Pure: the matched count and the clock are passed in.

#include <cstdint>

namespace hk::common {

class ReaderGate {
 public:
  ReaderGate(int wanted, std::int64_t settle_ns) : wanted_(wanted), settle_ns_(settle_ns) {}

  // Whether samples may go now, with `matched` readers matched at `now_ns`.
  bool open(int matched, std::int64_t now_ns) {
    if (open_ || wanted_ <= 0) return open_ = true;
    if (matched < wanted_) {
      matched_since_ns_ = -1;
      return false;
    }
    if (matched_since_ns_ < 0) matched_since_ns_ = now_ns;
    open_ = now_ns - matched_since_ns_ >= settle_ns_;
    return open_;
  }
  int wanted() const { return wanted_; }

 private:
  int wanted_;
  std::int64_t settle_ns_;
  std::int64_t matched_since_ns_ = -1;
  bool open_ = false;
};

}  // namespace hk::common
