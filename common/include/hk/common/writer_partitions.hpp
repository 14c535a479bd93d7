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
// Only a writer's partitions that are robot names (robot_name.hpp) are kept: no other can admit.
// Bounds: at most `capacity` writers in all, kMaxPerParticipant per remote participant (the
// first 12 bytes of the GUID) and kMaxPerRobot per robot, each with at most kMaxPartitions
// partitions. A writer beyond the first two or the last is not recorded (its samples are not
// admitted) and counted in refused_writers(); of a robot at its quota, the writer speaks for its
// other robots only, and for none it is refused too. With the secure profile a robot's own
// identity is granted its partition alone, so however many participants and writers it makes, it
// fills its robot's quota only and never the table that other robots' writers need.
// No DDS here: a writer is its 16-byte GUID. Thread-safe: discovery runs on Fast DDS's thread,
// admits() on the daemon's. admits() does not allocate.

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
  // A robot's daemons, the monitor and tools have about 15 writers in its partition (a restarted
  // daemon's old ones stay until their lease ends): 64 leaves room.
  static constexpr int kMaxPerRobot = 64;

  explicit WriterPartitions(std::size_t capacity) : capacity_(capacity) {}

  // A writer discovered, or the QoS of a known one changed. False when it is refused (a bound
  // above) and not recorded.
  bool discovered(const WriterGuid& writer, const std::vector<std::string>& partitions);
  void removed(const WriterGuid& writer);

  // True when `writer` is known and `robot` (a robot name) is one of its partitions.
  bool admits(const WriterGuid& writer, std::string_view robot) const;

  // A QoS change: a known writer's partitions narrow to those also in `partitions` (true); an
  // unknown writer is not recorded (false). One step under the lock.
  bool narrowed(const WriterGuid& writer, const std::vector<std::string>& partitions);
  std::size_t size() const;
  std::uint64_t refused_writers() const;
  // For a log line on a sample not admitted: "" while no writer was refused, else why it may be
  // ("; 3 writers were refused by the bounds of the table of writers").
  std::string refusal_note() const;

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  bool narrow_locked(const WriterGuid& writer, const std::vector<std::string>& partitions);
  void forget(const std::string& robot);

  std::map<WriterGuid, std::vector<std::string>> writers_;
  std::map<std::string, int, std::less<>> of_robot_;  // writers recorded per robot
  std::uint64_t refused_ = 0;
};

}  // namespace hk::common
