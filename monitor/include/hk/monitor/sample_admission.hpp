// SPDX-License-Identifier: Apache-2.0
#pragma once
// What hk-monitor admits from the wire, decided before a sample reaches the analysis, the records
// or a path (docs/design.md, "Failure behaviour"). A reader of every robot gets samples from
// writers of every partition, so a sample's key alone proves nothing:
//   sample()     a sample keyed `robot` is looked at only if the robot is wanted (--robot), its
//                name is an identifier (names reach folders and figure titles) and its writer
//                publishes in that robot's partition (with the secure profile: the permissions
//                grant the writer's identity that robot);
//   first_frame() a robot's entry is made only from a frame of this wire version with finite
//                values;
//   new_robot()  a robot is tracked only with 1 <= n <= SENSORS_MAX, 1 <= m <= MOTORS_MAX and
//                while fewer than max_robots are (a bound on memory and files);
//   frame()      a loop frame of a tracked robot must carry this wire version, the robot's size
//                and finite values, and come from the robot's pinned writer (one plant, one
//                controller per robot: a spoofer's frames never reach the spectra).
// The counters are the monitor's summary; logging is the caller's. No DDS; not thread-safe.

#include <cstddef>
#include <cstdint>
#include <string>

#include "hk/common/writer_partitions.hpp"
#include "hk/common/writer_pin.hpp"

namespace hk::monitor {

enum class Admission {
  kAdmitted,
  kNotWanted,         // another robot than --robot: ignored, not counted
  kBadName,           // not a robot name
  kOutsidePartition,  // its writer does not publish in the robot's partition
  kBadShape,          // n or m out of bounds (a new robot)
  kTooManyRobots,     // max_robots are tracked already
  kOtherWireVersion,
  kInvalid,        // wrong number of values, or NaN/Inf
  kForeignWriter,  // valid, from another writer than the pinned one
};

// Whether every value is finite (no NaN, no Inf).
bool all_finite(const double* values, std::size_t count);

struct AdmissionCounters {
  std::uint64_t bad_names = 0, outside_partition = 0, refused_robots = 0, other_wire_version = 0;
  std::uint64_t bad_shape = 0;         // a new robot's n or m out of bounds
  std::uint64_t bad_first_frames = 0;  // a new robot's first frame with NaN or Inf
};

class SampleAdmission {
 public:
  struct Limits {
    int max_sensors = 0, max_motors = 0;  // the IDL's bounds
    unsigned wire_version = 0;            // the one this monitor reads
  };

  // `only_robot`: empty for every robot.
  SampleAdmission(std::string only_robot, int max_robots, const Limits& limits);

  Admission sample(const std::string& robot, const hk::common::WriterGuid& writer,
                   const hk::common::WriterPartitions& partitions);
  // `tracked`: robots tracked now. kTooManyRobots is counted in refused_robots; so is a robot
  // the caller could not set up after all (refuse()).
  Admission new_robot(int n, int m, std::size_t tracked);
  void refuse() { ++counters_.refused_robots; }
  Admission wire_version(unsigned version);
  // The first frame of a robot not tracked yet, before it may make the robot's entry: this wire
  // version and finite values (its size is what the entry will expect).
  Admission first_frame(unsigned version, const double* values, std::size_t count);
  // wire_version(), then the size and values, then the pin.
  Admission frame(hk::common::WriterPin& pin, unsigned version, const double* values,
                  std::size_t count, int expected, const hk::common::WriterGuid& writer,
                  std::int64_t now_ns);

  const AdmissionCounters& counters() const { return counters_; }

 private:
  std::string only_robot_;
  int max_robots_;
  Limits limits_;
  AdmissionCounters counters_;
};

}  // namespace hk::monitor
