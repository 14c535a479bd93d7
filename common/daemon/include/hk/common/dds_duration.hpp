// SPDX-License-Identifier: Apache-2.0
#pragma once
// Fast DDS's Duration_t (seconds + nanoseconds) from our clock's nanoseconds or from seconds.
// Precondition: 0 <= the duration < 2^31 s.

#include <cmath>
#include <cstdint>

#include <fastdds/rtps/common/Time_t.h>

namespace hk::common {

inline eprosima::fastrtps::Duration_t dds_duration_ns(std::int64_t ns) {
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ns / 1'000'000'000),
                                        static_cast<std::uint32_t>(ns % 1'000'000'000));
}

inline eprosima::fastrtps::Duration_t dds_duration_s(double seconds) {
  return dds_duration_ns(static_cast<std::int64_t>(std::llround(seconds * 1e9)));
}

}  // namespace hk::common
