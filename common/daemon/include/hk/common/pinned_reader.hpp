// SPDX-License-Identifier: Apache-2.0
#pragma once
// The reader of a single-robot daemon's loop topic: a FleetReader (fleet_reader.hpp) of one
// robot, with the robot's index left out of every call. What it admits and why: fleet_reader.hpp.

#include <functional>
#include <string>

#include "hk/common/fleet_reader.hpp"

namespace hk::common {

template <typename T, typename PubSubType>
class PinnedReader {
 public:
  using Fleet = FleetReader<T, PubSubType>;
  static constexpr int kCapacity = Fleet::kCapacity;
  // Fills `reason` and returns false when a sample is not valid.
  using Check = std::function<bool(const T&, char* reason, std::size_t size)>;

  // `what` names the samples in logs ("sensor frame"); `robot` must be a robot name (else
  // std::invalid_argument).
  PinnedReader(DdsParticipant& participant, const std::string& topic, const std::string& robot,
               const fdds::DataReaderQos& qos, Check check, RateLimitedLog& log, const char* what,
               std::int64_t release_after_ns)
      : reader_(
            participant, topic, RobotRoster::of_one(robot), qos,
            [check = std::move(check)](int, const T& sample, char* reason, std::size_t size) {
              return check(sample, reason, size);
            },
            log, what, release_after_ns) {}

  bool take_next(T& out) { return reader_.take_next(0, out); }
  bool take_newest(T& out) { return reader_.take_newest(0, out); }
  fdds::Condition& data_condition() { return reader_.data_condition(); }
  void release_pin() { reader_.release_pin(0); }
  PinnedReaderCounters counters() const { return reader_.counters(0); }

 private:
  Fleet reader_;
};

}  // namespace hk::common
