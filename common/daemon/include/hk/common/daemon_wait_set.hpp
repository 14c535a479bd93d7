// SPDX-License-Identifier: Apache-2.0
#pragma once
// One thread's wait: a Fast DDS WaitSet holding the conditions of the readers it serves and a
// guard condition that the shutdown watcher triggers (shutdown_signal.hpp), so a thread waits
// until data comes, the shutdown is asked for, or its next duty is due (health, a view), and
// never polls. Real-time safe once made (the active list is reserved).

#include <cstdint>

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>

namespace hk::common {

class DaemonWaitSet {
 public:
  DaemonWaitSet();
  ~DaemonWaitSet();
  DaemonWaitSet(const DaemonWaitSet&) = delete;
  DaemonWaitSet& operator=(const DaemonWaitSet&) = delete;

  // A condition that ends the wait when triggered; it must outlive this wait set.
  void attach(eprosima::fastdds::dds::Condition& condition);
  // Returns when an attached condition is triggered, on shutdown, or at `deadline_ns`
  // (CLOCK_MONOTONIC) at the latest.
  void wait_until(std::int64_t deadline_ns);

 private:
  eprosima::fastdds::dds::GuardCondition shutdown_;
  eprosima::fastdds::dds::WaitSet wait_set_;
  eprosima::fastdds::dds::ConditionSeq active_;
  int callback_id_ = 0;
};

}  // namespace hk::common
