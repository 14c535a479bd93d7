// SPDX-License-Identifier: Apache-2.0
#include "hk/common/topic_qos.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "hk/common/dds_duration.hpp"

namespace hk::common {
namespace {

// Samples a history allocates at its creation (Fast DDS's default is 100).
constexpr int kInitiallyAllocatedSamples = 100;

enum class Memory { kPreallocated, kToSize };

// The robots an endpoint is made for: 1 to kMaxFleetRobots.
int checked_robots(int robots) {
  if (robots < 1 || robots > kMaxFleetRobots) {
    throw std::invalid_argument("a DDS endpoint for " + std::to_string(robots) + " robots (1 to " +
                                std::to_string(kMaxFleetRobots) + ")");
  }
  return robots;
}

// `instances`: a writer's robots, a reader's bound (topic_qos.hpp).
template <typename Qos>
void common_settings(Qos& qos, fdds::ReliabilityQosPolicyKind reliability,
                     fdds::DurabilityQosPolicyKind durability, int depth, int instances,
                     Memory memory) {
  qos.reliability().kind = reliability;
  qos.durability().kind = durability;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  qos.resource_limits().max_instances = instances;
  qos.resource_limits().max_samples_per_instance = depth;
  qos.resource_limits().max_samples = depth * instances;
  qos.resource_limits().allocated_samples =
      std::min(qos.resource_limits().max_samples, kInitiallyAllocatedSamples);
  qos.endpoint().history_memory_policy =
      memory == Memory::kPreallocated
          ? eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE
          : eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  qos.data_sharing().off();
}

fdds::DataReaderQos loop_reader(int depth, int instances) {
  fdds::DataReaderQos qos;
  common_settings(qos, fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, depth,
                  instances, Memory::kPreallocated);
  qos.deadline().period = dds_duration_s(kLoopReaderDeadline_s);
  return qos;
}

}  // namespace

fdds::DataWriterQos loop_writer_qos(double period_s, int robots) {
  fdds::DataWriterQos qos;
  common_settings(qos, fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 1,
                  checked_robots(robots), Memory::kPreallocated);
  qos.deadline().period = dds_duration_s(std::min(period_s, kLoopReaderDeadline_s));
  qos.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  return qos;
}

fdds::DataReaderQos loop_reader_qos(int depth) { return loop_reader(depth, kMaxFleetRobots); }

fdds::DataReaderQos pinned_reader_qos(int robots) {
  checked_robots(robots);
  // Room for the largest fleet's keys whatever this reader's own robots: a fleet writer's other
  // robots (siblings) take instances too, and the reader never gets them back (topic_qos.hpp).
  const int instances = kMaxFleetRobots + kPinnedReaderSpareInstances;
  // Fast DDS 2.9 sizes a keep-last reader's history as depth x instances, whatever max_samples.
  const int depth = robots == 1
                        ? kPinnedReaderDepth
                        : std::max(kPinnedFleetReaderDepth, kPinnedReaderSamples / instances);
  return loop_reader(depth, instances);
}

fdds::DataWriterQos params_writer_qos(int robots) {
  fdds::DataWriterQos qos;
  common_settings(qos, fdds::RELIABLE_RELIABILITY_QOS, fdds::TRANSIENT_LOCAL_DURABILITY_QOS, 32,
                  checked_robots(robots), Memory::kToSize);
  return qos;
}

fdds::DataReaderQos params_reader_qos(int instances) {
  fdds::DataReaderQos qos;
  common_settings(qos, fdds::RELIABLE_RELIABILITY_QOS, fdds::TRANSIENT_LOCAL_DURABILITY_QOS, 32,
                  checked_robots(instances), Memory::kToSize);
  return qos;
}

fdds::DataWriterQos state_writer_qos(int robots) {
  fdds::DataWriterQos qos;
  common_settings(qos, fdds::RELIABLE_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 8,
                  checked_robots(robots), Memory::kToSize);
  return qos;
}

fdds::DataReaderQos state_reader_qos(int depth) {
  fdds::DataReaderQos qos;
  common_settings(qos, fdds::RELIABLE_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, depth,
                  kMaxFleetRobots, Memory::kToSize);
  return qos;
}

}  // namespace hk::common
