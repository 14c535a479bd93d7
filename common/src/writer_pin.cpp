// SPDX-License-Identifier: Apache-2.0
#include "hk/common/writer_pin.hpp"

#include <cstdio>

namespace hk::common {

std::string guid_text(const WriterGuid& g) {
  char text[kGuidTextSize];
  format_guid(g, text);
  return text;
}

void format_guid(const WriterGuid& g, char* text) {
  std::snprintf(text, kGuidTextSize,
                "%02x.%02x.%02x.%02x.%02x.%02x.%02x.%02x.%02x.%02x.%02x.%02x|%x.%x.%x.%x", g[0],
                g[1], g[2], g[3], g[4], g[5], g[6], g[7], g[8], g[9], g[10], g[11], g[12], g[13],
                g[14], g[15]);
}

WriterPin::Verdict WriterPin::offer(const WriterGuid& writer, std::int64_t now_ns) {
  if (pinned_ && writer == writer_) {
    last_ns_ = now_ns;
    return Verdict::kPinned;
  }
  if (pinned_ && now_ns - last_ns_ <= release_after_ns_) {
    bool known = false;
    for (int i = 0; i < tracked_ && !known; ++i) known = others_[i] == writer;
    if (!known && tracked_ < kMaxTracked) others_[tracked_++] = writer;
    return Verdict::kForeign;
  }
  if (pinned_) ++releases_;  // the pinned writer fell silent: follow the new one
  pinned_ = true;
  writer_ = writer;
  last_ns_ = now_ns;
  for (int i = 0; i < tracked_; ++i) {  // the new pin is no longer "another" writer
    if (others_[i] == writer) others_[i] = others_[--tracked_];
  }
  return Verdict::kPinnedNow;
}

void WriterPin::writer_gone(const WriterGuid& writer) {
  if (pinned_ && writer == writer_) {
    pinned_ = false;
    ++releases_;
  }
  for (int i = 0; i < tracked_; ++i) {
    if (others_[i] == writer) {
      others_[i] = others_[--tracked_];
      break;
    }
  }
}

}  // namespace hk::common
