// SPDX-License-Identifier: Apache-2.0
#pragma once
// QoS of every topic of the wire contract (docs/design.md, "Wire contract"), set explicitly:
// nothing is left to Fast DDS's defaults (its writers default to reliable + transient-local and its
// data-sharing to AUTO).
//   loop    hk/sensors, hk/motors: best-effort, volatile, keep-last 1; a writer offers its own
//           period as deadline, a reader requests kLoopReaderDeadline_s (staleness is acted on by
//           the daemons themselves, at their own thresholds: safe state, learning freeze)
//   params  hk/params, hk/param_status: reliable, transient-local, keep-last 32
//   state   hk/state, hk/pose, hk/health, hk/monitor_report: reliable, volatile, keep-last 8
// Deadlines match only when the writer's offered period is no longer than the reader's requested
// one: a writer offers its own period, a reader requests what it tolerates.

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "hk/common/robot_roster.hpp"

namespace hk::common {

namespace fdds = eprosima::fastdds::dds;

// Instances (robots): a writer holds one per robot it writes for, and never frees one (its
// keep-last history keeps each instance's last sample), so a writer is made for the robots it
// serves: 1 for a single-robot daemon, the fleet's size (at most kMaxFleetRobots) for a fleet,
// kMaxFleetRobots for the monitor's writers of every robot. A write for one robot more fails,
// and is counted (TopicWriter::failed_writes()). Readers: Fast DDS 2.9.1 never frees a reader's
// instance either (below); the monitor's readers of every robot hold kMaxFleetRobots, a
// controller's hk/params reader kParamsReaderInstances (a request is at most about 130 KB: its
// history's bound is depth x instances of those).
// Memory: the loop topics' histories are preallocated (no allocation on the hot path); the
// large state and parameter samples (up to about 260 KB at the IDL's bounds) are allocated to
// their real size and reused (DYNAMIC_REUSABLE), so a keep-last history of many robots does not
// reserve each sample at its bound.

// Longer than any writer's period, so that every loop writer matches every loop reader.
inline constexpr double kLoopReaderDeadline_s = 10.0;

fdds::DataWriterQos loop_writer_qos(double period_s, int robots = 1);
// depth > 1 for observers that must see every frame (the monitor), not only the newest.
fdds::DataReaderQos loop_reader_qos(int depth = 1);
// A daemon's reader of its own robots' loop topic (fleet_reader.hpp): its listener drains the
// history as samples arrive, and for one robot the history is deep enough (kPinnedReaderDepth,
// about 0.1 s of a 10 kHz flood) that a listener held off the CPU for a while does not lose the
// plant's frames to a flood. Every key that reaches it takes an instance, its own robots', a
// fleet writer's other robots' (siblings: a fleet plant writes in all its robots' partitions)
// and invented ones alike, and Fast DDS 2.9.1 never frees an instance of a reader (measured in
// integration.fleet_reader; later versions reuse empty ones). So it holds kMaxFleetRobots
// instances and kPinnedReaderSpareInstances more: a robot heard from keeps its instance whatever
// comes after, but keys that reach the reader before one of its robots' first sample can use
// them all up for good, and a robot not heard from yet is then never received: FleetReader
// says so (instances_spent). A fleet's reader is kPinnedReaderSamples / instances deep (at least
// kPinnedFleetReaderDepth), which bounds the history; one robot's is kPinnedReaderDepth deep.
inline constexpr int kPinnedReaderDepth = 1024;
inline constexpr int kPinnedFleetReaderDepth = 64;
inline constexpr int kPinnedReaderSpareInstances = 63;
inline constexpr int kPinnedReaderSamples = 65536;
fdds::DataReaderQos pinned_reader_qos(int robots = 1);
fdds::DataWriterQos params_writer_qos(int robots = 1);
// The hk/params reader of one robot holds its robot and kParamsReaderInstances - 1 keys more;
// hk-param's and the monitor's readers of statuses take what they need.
inline constexpr int kParamsReaderInstances = 64;
fdds::DataReaderQos params_reader_qos(int instances = kParamsReaderInstances);
fdds::DataWriterQos state_writer_qos(int robots = 1);
fdds::DataReaderQos state_reader_qos(int depth = 8);

}  // namespace hk::common
