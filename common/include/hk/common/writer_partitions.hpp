// SPDX-License-Identifier: Apache-2.0
#pragma once
// Which robots each remote writer may speak for, learnt from discovery and charged once matched.
// Each robot's samples live in the DDS partition named for it (topic_names.hpp), and with the
// secure profile the permissions grant partitions per identity, so the partitions of a writer
// that matched one of this participant's readers are those it may publish in. A reader of every
// robot (the monitor's "*") gets samples from writers of many partitions; a sample of robot R is
// admissible only from a matched writer with the partition R itself (literally: a writer in "*"
// or "r*" speaks for no robot; our daemons write in their robots' partitions only), so the plant
// of robot A cannot speak for B even though the sample's key says B.
//
// Two steps, because Fast DDS reports a writer at discovery, before access control has decided
// on its pairing, and reports the match without the writer's partitions:
//   - discovered(): the writer's partitions that are robot names (robot_name.hpp), each once,
//     are kept as a candidate. A candidate admits nothing and is charged to no robot;
//   - matched(): a reader of this participant was paired with the writer (with the secure
//     profile: its permissions were checked), and the candidate becomes a writer that admits
//     samples, charged to each robot it names. A match reported before the discovery is kept
//     (pending) until the discovery comes.
// So writers that access control refuses, or that match none of the daemon's readers, never take
// a robot's room: an identity can fill only the quota of robots it is granted.
// A writer's partitions never widen: Fast DDS reports a QoS change of a matched writer before its
// access control refuses it, and keeps the match, so a changed list only narrows what is known
// (the intersection with the list it was discovered with).
//
// Bounds (a writer beyond one is not charged, its samples are not admitted, and it is counted in
// refused_writers()):
//   - matched writers: at most `capacity` in all, kMaxPerParticipant per remote participant (the
//     first 12 bytes of the GUID), kMaxPerRobot naming any one robot (a robot whose quota is full
//     is dropped from a new writer's record; a writer left with none is refused), and
//     kMaxPartitionEntries robots summed over all records;
//   - candidates: at most `capacity`; when full, the oldest candidate of the remote participant
//     holding the most is forgotten (a flood forgets its own first: a daemon's writer is a
//     candidate only between its discovery and its match, milliseconds);
//   - pending matches: at most `capacity`;
//   - a writer naming more than kMaxPartitions partitions is refused at discovery.
// No DDS here: a writer is its 16-byte GUID. Thread-safe: discovery and matching run on Fast
// DDS's threads, admits() on the daemon's. admits() does not allocate.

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
  // Our daemons have about ten writers a robot (plant, controller, operator, monitors), and a
  // restarted daemon's old ones stay until its lease ends.
  static constexpr int kMaxPerRobot = 32;
  // A fleet of 256 robots writes every topic in 256 partitions: about 3000 entries.
  static constexpr std::size_t kMaxPartitionEntries = 65536;

  explicit WriterPartitions(std::size_t capacity) : capacity_(capacity) {}

  // A writer discovered. False when it is not recorded: refused by a bound above, or naming no
  // robot. A known writer (candidate or matched) is narrowed instead.
  bool discovered(const WriterGuid& writer, const std::vector<std::string>& partitions);
  // A QoS change: a known writer's partitions narrow to those also in `partitions` (true); an
  // unknown writer is not recorded (false). One step under the lock.
  bool narrowed(const WriterGuid& writer, const std::vector<std::string>& partitions);
  void removed(const WriterGuid& writer);

  // One of this participant's readers matched, or unmatched, `writer`. A writer is charged while
  // at least one reader matches it; unmatched by all, it is a candidate again.
  void matched(const WriterGuid& writer);
  void unmatched(const WriterGuid& writer);

  // True when `writer` is matched and charged, and `robot` (a robot name) is one of its
  // partitions.
  bool admits(const WriterGuid& writer, std::string_view robot) const;

  std::size_t size() const;          // matched writers charged
  std::size_t most_matched() const;  // the most charged at once so far
  std::size_t candidates() const;    // discovered writers not matched (or not yet)
  std::uint64_t refused_writers() const;
  // For a log line on a sample not admitted: "" while no writer was refused, else a reason it may
  // have (a constant; no lock, no allocation).
  const char* refusal_note() const;

 private:
  struct Matched {
    std::vector<std::string> robots;
    int matches = 0;
  };
  struct Candidate {
    std::vector<std::string> robots;
    std::uint64_t order = 0;
  };

  bool narrow_locked(const WriterGuid& writer, const std::vector<std::string>& partitions);
  void add_candidate_locked(const WriterGuid& writer, std::vector<std::string> robots);
  bool charge_locked(const WriterGuid& writer, std::vector<std::string> robots, int matches);
  void uncharge_locked(const std::vector<std::string>& robots);
  void refuse() { refused_.fetch_add(1, std::memory_order_relaxed); }

  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::map<WriterGuid, Matched> writers_;
  std::map<WriterGuid, Candidate> candidates_;
  std::map<WriterGuid, int> pending_;  // matches of writers not discovered yet
  std::map<std::string, int, std::less<>> per_robot_;
  std::size_t entries_ = 0;  // robots summed over writers_
  std::size_t most_ = 0;
  std::uint64_t next_order_ = 0;
  std::atomic<std::uint64_t> refused_{0};
};

}  // namespace hk::common
