// SPDX-License-Identifier: Apache-2.0
#include "hk/common/writer_quota.hpp"

#include <algorithm>

namespace hk::common {

void WriterQuota::refill(Bucket& b, std::int64_t now_ns) const {
  const double elapsed = static_cast<double>(std::max<std::int64_t>(now_ns - b.last_ns, 0));
  b.tokens = std::min(burst_, b.tokens + elapsed * per_ns_);
  b.last_ns = std::max(b.last_ns, now_ns);
}

bool WriterQuota::take(const WriterGuid& writer, std::int64_t now_ns) {
  Bucket* bucket = nullptr;
  Bucket* free_slot = nullptr;
  for (Bucket& b : buckets_) {
    if (b.used && b.writer == writer) {
      bucket = &b;
      break;
    }
    if (free_slot != nullptr) continue;
    if (b.used) refill(b, now_ns);
    // A bucket that has refilled to its burst is as good as untracked: its slot may be reused.
    if (!b.used || b.tokens >= burst_) free_slot = &b;
  }
  if (bucket == nullptr && free_slot != nullptr) {
    bucket = free_slot;
    *bucket = Bucket{writer, burst_, now_ns, true};
  }
  if (bucket == nullptr) {  // every slot busy: one shared bucket, empty at first
    if (!overflow_.used) overflow_ = Bucket{WriterGuid{}, 0, now_ns, true};
    bucket = &overflow_;
  }
  refill(*bucket, now_ns);
  if (bucket->tokens < 1.0) {
    ++refused_;
    return false;
  }
  bucket->tokens -= 1.0;
  return true;
}

}  // namespace hk::common
