// SPDX-License-Identifier: Apache-2.0
#pragma once
// Which robots each remote writer may speak for, learnt from discovery. Each robot's samples live
// in the DDS partition named for it (topic_names.hpp), and with the secure profile the
// permissions grant partitions per identity, so the partitions a writer was matched with are
// those it may publish in. A reader of every robot (the monitor's "*") gets samples from writers
// of many partitions; a sample of robot R is admissible only from a writer with the partition R
// itself (literally: a writer in "*" or "r*" speaks for no robot; our daemons write in their
// robot's partition only), so the plant of robot A cannot speak for B even though the sample's
// key says B.
// A writer's partitions never widen: Fast DDS reports a QoS change of a matched writer before its
// access control refuses it, and keeps the match, so a changed list only narrows what is known
// (the intersection with the list it was matched with).
// Only a writer's partitions that are robot names (robot_name.hpp) are kept, each once; a writer
// naming none (say "*") is not recorded: it could admit nothing.
// Bounds: at most `capacity` writers in all and kMaxPerParticipant per remote participant (the
// first 12 bytes of the GUID), each with at most kMaxPartitions partitions; a writer beyond them
// is not recorded (its samples are not admitted) and counted in refused_writers().
// Not bounded per robot: Fast DDS reports a writer at discovery, before access control refuses
// its pairing, so with the secure profile any authenticated identity can announce writers in any
// robot's partition; a quota by partition would let 64 such announcements lock every robot out.
// A bound that holds would charge writers once matched (README, "DDS participants and QoS").
// No DDS here: a writer is its 16-byte GUID. Thread-safe: discovery runs on Fast DDS's thread,
// admits() on the daemon's. admits() does not allocate.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "hk/common/writer_pin.hpp"

namespace hk::common {

class WriterPartitions {
 public:
  // A fleet controller of kMaxFleetRobots robots has three writers a robot (state, parameter
  // statuses, health) and its motor writer: 1024 leaves room, and a quarter of the daemon's
  // table (dds_participant.hpp) for any one participant.
  static constexpr int kMaxPerParticipant = 1024;
  static constexpr std::size_t kMaxPartitions = 1024;

  explicit WriterPartitions(std::size_t capacity) : capacity_(capacity) {}

  // A writer discovered, or the QoS of a known one changed. False when it is not recorded: refused
  // by a bound above, or naming no robot.
  bool discovered(const WriterGuid& writer, const std::vector<std::string>& partitions);
  void removed(const WriterGuid& writer);

  // True when `writer` is known and `robot` (a robot name) is one of its partitions.
  bool admits(const WriterGuid& writer, std::string_view robot) const;

  // A QoS change: a known writer's partitions narrow to those also in `partitions` (true); an
  // unknown writer is not recorded (false). One step under the lock.
  bool narrowed(const WriterGuid& writer, const std::vector<std::string>& partitions);
  std::size_t size() const;
  std::uint64_t refused_writers() const;
  // For a log line on a sample not admitted: "" while no writer was refused, else a reason it may
  // have (a constant; no lock, no allocation).
  const char* refusal_note() const;

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  bool narrow_locked(const WriterGuid& writer, const std::vector<std::string>& partitions);

  std::map<WriterGuid, std::vector<std::string>> writers_;
  std::atomic<std::uint64_t> refused_{0};
};

}  // namespace hk::common
