// SPDX-License-Identifier: Apache-2.0
#include "hk/common/daemon_wait_set.hpp"

#include <algorithm>

#include "hk/common/dds_duration.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/shutdown_signal.hpp"

namespace hk::common {

DaemonWaitSet::DaemonWaitSet() {
  active_.reserve(16);
  wait_set_.attach_condition(shutdown_);
  callback_id_ = add_shutdown_callback([this] { shutdown_.set_trigger_value(true); });
}

DaemonWaitSet::~DaemonWaitSet() {
  remove_shutdown_callback(callback_id_);
  wait_set_.detach_condition(shutdown_);
}

void DaemonWaitSet::attach(eprosima::fastdds::dds::Condition& condition) {
  wait_set_.attach_condition(condition);
}

void DaemonWaitSet::wait_until(std::int64_t deadline_ns) {
  if (shutdown_requested()) return;
  const std::int64_t wait_ns = std::max<std::int64_t>(deadline_ns - monotonic_ns(), 0);
  wait_set_.wait(active_, dds_duration_ns(wait_ns));
}

}  // namespace hk::common
