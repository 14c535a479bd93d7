// SPDX-License-Identifier: Apache-2.0
#include "hk/common/topic_qos.hpp"

#include <algorithm>

#include "hk/common/dds_duration.hpp"

namespace hk::common {
namespace {

template <typename Qos>
void common_settings(Qos& qos, fdds::ReliabilityQosPolicyKind reliability,
                     fdds::DurabilityQosPolicyKind durability, int depth) {
  qos.reliability().kind = reliability;
  qos.durability().kind = durability;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  // Many robots share a topic (one instance each): Fast DDS's default of 10 instances is too few.
  qos.resource_limits().max_instances = kMaxRobotsPerTopic;
  qos.resource_limits().max_samples_per_instance = depth;
  qos.resource_limits().max_samples = depth * kMaxRobotsPerTopic;
  qos.data_sharing().off();
}

}  // namespace

fdds::DataWriterQos loop_writer_qos(double period_s) {
  fdds::DataWriterQos qos;
  common_settings(qos, fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 1);
  qos.deadline().period = dds_duration_s(std::min(period_s, kLoopReaderDeadline_s));
  qos.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  return qos;
}

fdds::DataReaderQos loop_reader_qos(int depth) {
  fdds::DataReaderQos qos;
  common_settings(qos, fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, depth);
  qos.deadline().period = dds_duration_s(kLoopReaderDeadline_s);
  return qos;
}

fdds::DataReaderQos pinned_reader_qos() { return loop_reader_qos(kPinnedReaderDepth); }

fdds::DataWriterQos params_writer_qos() {
  fdds::DataWriterQos qos;
  common_settings(qos, fdds::RELIABLE_RELIABILITY_QOS, fdds::TRANSIENT_LOCAL_DURABILITY_QOS, 32);
  return qos;
}

fdds::DataReaderQos params_reader_qos() {
  fdds::DataReaderQos qos;
  common_settings(qos, fdds::RELIABLE_RELIABILITY_QOS, fdds::TRANSIENT_LOCAL_DURABILITY_QOS, 32);
  return qos;
}

fdds::DataWriterQos state_writer_qos() {
  fdds::DataWriterQos qos;
  common_settings(qos, fdds::RELIABLE_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 8);
  return qos;
}

fdds::DataReaderQos state_reader_qos(int depth) {
  fdds::DataReaderQos qos;
  common_settings(qos, fdds::RELIABLE_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, depth);
  return qos;
}

}  // namespace hk::common
