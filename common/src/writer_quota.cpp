// SPDX-License-Identifier: Apache-2.0
#include "hk/common/writer_quota.hpp"

#include <algorithm>

namespace hk::common {

bool WriterQuota::take(const WriterGuid& writer, std::int64_t now_ns) {
  Bucket* bucket = nullptr;
  Bucket* oldest = &buckets_[0];
  for (Bucket& b : buckets_) {
    if (b.used && b.writer == writer) {
      bucket = &b;
      break;
    }
    if (!b.used || (oldest->used && b.last_ns < oldest->last_ns)) oldest = &b;
  }
  if (bucket == nullptr) {
    bucket = oldest;
    *bucket = Bucket{writer, burst_, now_ns, true};
  }
  const double elapsed = static_cast<double>(std::max<std::int64_t>(now_ns - bucket->last_ns, 0));
  bucket->tokens = std::min(burst_, bucket->tokens + elapsed * per_ns_);
  bucket->last_ns = now_ns;
  if (bucket->tokens < 1.0) {
    ++refused_;
    return false;
  }
  bucket->tokens -= 1.0;
  return true;
}

}  // namespace hk::common
