// SPDX-License-Identifier: Apache-2.0
#pragma once
// DDS topic names of the wire contract (idl/). Every sample carries the robot name as its key,
// so one domain holds many robots on the same topics. Each robot's samples, on every topic, are
// written and read in the DDS partition named for the robot (its name itself); a reader of every
// robot uses the partition kEveryRobot. With the secure profile the permissions grant partitions,
// so an identity can be limited to some robots (deploy/security/make-security.sh --robots).

#include <cstdint>
#include <string_view>

namespace hk::topics {

inline constexpr const char* kSensors = "hk/sensors";  // SensorFrame, plant -> controller
inline constexpr const char* kMotors = "hk/motors";    // MotorFrame, controller -> plant
inline constexpr const char* kState = "hk/state";      // ControllerState, controller -> monitor
inline constexpr const char* kParams = "hk/params";    // ParameterUpdate, operator -> controller
inline constexpr const char* kParamStatus =
    "hk/param_status";                               // ParameterStatus, controller -> operator
inline constexpr const char* kPose = "hk/pose";      // PlantPose, plant -> monitor
inline constexpr const char* kHealth = "hk/health";  // DaemonHealth, every daemon
inline constexpr const char* kMonitorReport =
    "hk/monitor_report";  // MonitorReport, monitor -> anyone

// The number of topics above, and each one's place in that list (0 for kSensors ... 7 for
// kMonitorReport; kTopicCount for any other name). The table of writers keeps a robot's quota per
// topic (writer_partitions.hpp). A slot lives only in one process's memory, so adding a topic
// (which renumbers the later ones) changes nothing on the wire.
inline constexpr std::uint8_t kTopicCount = 8;
inline std::uint8_t topic_slot(std::string_view topic) {
  constexpr const char* kAll[] = {kSensors,     kMotors, kState,  kParams,
                                  kParamStatus, kPose,   kHealth, kMonitorReport};
  static_assert(sizeof(kAll) / sizeof(kAll[0]) == kTopicCount, "kTopicCount: every topic above");
  std::uint8_t slot = 0;
  for (const char* name : kAll) {
    if (topic == name) return slot;
    ++slot;
  }
  return slot;
}

// The partition of a reader of every robot (a DDS partition pattern).
inline constexpr const char* kEveryRobot = "*";

}  // namespace hk::topics
