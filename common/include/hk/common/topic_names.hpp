// SPDX-License-Identifier: Apache-2.0
#pragma once
// DDS topic names of the wire contract (idl/). Every sample carries the robot name as its key,
// so one domain holds many robots on the same topics. Each robot's samples, on every topic, are
// written and read in the DDS partition named for the robot (its name itself); a reader of every
// robot uses the partition kEveryRobot. With the secure profile the permissions grant partitions,
// so an identity can be limited to some robots (deploy/security/make-security.sh --robots).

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

// The partition of a reader of every robot (a DDS partition pattern).
inline constexpr const char* kEveryRobot = "*";

}  // namespace hk::topics
