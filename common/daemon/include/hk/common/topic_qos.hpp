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

namespace hk::common {

namespace fdds = eprosima::fastdds::dds;

// Robots (instances) one reader or writer holds at a time.
inline constexpr int kMaxRobotsPerTopic = 64;

// Longer than any writer's period, so that every loop writer matches every loop reader.
inline constexpr double kLoopReaderDeadline_s = 10.0;

fdds::DataWriterQos loop_writer_qos(double period_s);
// depth > 1 for observers that must see every frame (the monitor), not only the newest.
fdds::DataReaderQos loop_reader_qos(int depth = 1);
// A daemon's reader of its own robot's loop topic (pinned_reader.hpp): its listener drains the
// history as samples arrive, and the history is deep enough (kPinnedReaderDepth, about 0.1 s of
// a 10 kHz flood) that a listener held off the CPU for a while does not lose the plant's frames
// to a flood; at most kPinnedReaderSamples samples over all robots (a bound on memory).
inline constexpr int kPinnedReaderDepth = 1024;
inline constexpr int kPinnedReaderSamples = 4096;
fdds::DataReaderQos pinned_reader_qos();
fdds::DataWriterQos params_writer_qos();
fdds::DataReaderQos params_reader_qos();
fdds::DataWriterQos state_writer_qos();
fdds::DataReaderQos state_reader_qos(int depth = 8);

}  // namespace hk::common
