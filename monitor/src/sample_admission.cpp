// SPDX-License-Identifier: Apache-2.0
#include "hk/monitor/sample_admission.hpp"

#include <cmath>
#include <utility>

#include "hk/common/robot_name.hpp"

namespace hk::monitor {

SampleAdmission::SampleAdmission(std::string only_robot, int max_robots, const Limits& limits)
    : only_robot_(std::move(only_robot)), max_robots_(max_robots), limits_(limits) {}

Admission SampleAdmission::sample(const std::string& robot, const hk::common::WriterGuid& writer,
                                  const hk::common::WriterPartitions& partitions) {
  if (!only_robot_.empty() && robot != only_robot_) return Admission::kNotWanted;
  if (!hk::common::is_robot_name(robot)) {
    ++counters_.bad_names;
    return Admission::kBadName;
  }
  if (!partitions.admits(writer, robot)) {
    ++counters_.outside_partition;
    return Admission::kOutsidePartition;
  }
  return Admission::kAdmitted;
}

Admission SampleAdmission::new_robot(int n, int m, std::size_t tracked) {
  if (n < 1 || m < 1 || n > limits_.max_sensors || m > limits_.max_motors) {
    ++counters_.bad_shape;
    return Admission::kBadShape;
  }
  if (tracked >= static_cast<std::size_t>(max_robots_)) {
    ++counters_.refused_robots;
    return Admission::kTooManyRobots;
  }
  return Admission::kAdmitted;
}

Admission SampleAdmission::wire_version(unsigned version) {
  if (version == limits_.wire_version) return Admission::kAdmitted;
  ++counters_.other_wire_version;
  return Admission::kOtherWireVersion;
}

bool all_finite(const double* values, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
}

Admission SampleAdmission::first_frame(unsigned version, const double* values, std::size_t count) {
  if (wire_version(version) != Admission::kAdmitted) return Admission::kOtherWireVersion;
  if (all_finite(values, count)) return Admission::kAdmitted;
  ++counters_.bad_first_frames;
  return Admission::kInvalid;
}

Admission SampleAdmission::frame(hk::common::WriterPin& pin, unsigned version, const double* values,
                                 std::size_t count, int expected,
                                 const hk::common::WriterGuid& writer, std::int64_t now_ns) {
  if (wire_version(version) != Admission::kAdmitted) return Admission::kOtherWireVersion;
  if (static_cast<int>(count) != expected || !all_finite(values, count)) {
    return Admission::kInvalid;
  }
  if (pin.offer(writer, now_ns) == hk::common::WriterPin::Verdict::kForeign) {
    return Admission::kForeignWriter;
  }
  return Admission::kAdmitted;
}

}  // namespace hk::monitor
