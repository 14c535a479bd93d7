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
//     samples, charged to each robot it names. Fast DDS 2.9.1 reports a writer's discovery
//     before its match (measured with the default and the secure profile); a match of a writer
//     that discovery did not record (another partition, no robot, refused) is ignored.
// So writers that access control refuses, or that match none of the daemon's readers, never take
// a robot's room.
// A writer's partitions never widen: Fast DDS reports a QoS change of a matched writer before its
// access control refuses it, and keeps the match, so a changed list only narrows what is known
// (the intersection with the list it was discovered with). A writer narrowed to no robot is
// forgotten: it admits nothing, and keeps no room; one narrowed to robots it waits for only waits
// as a whole.
//
// Bounds (a writer beyond one is not charged and its samples are not admitted; each refusal is
// counted in refused_writers()):
//   - matched writers: at most `capacity` in all, kMaxPerParticipant per remote participant (the
//     first 12 bytes of the GUID), kMaxPerRobot charged with any one robot on any one topic (a
//     robot's quota is per topic: the writers of one topic never take the places of another's),
//     and
//     kMaxPartitionEntries charged robots summed over all records. A robot whose quota is full
//     waits in a new writer's record, not admitted (pending; at most kMaxPendingPerRobot writers
//     wait for one robot on one topic and kMaxPendingEntries in all; beyond, the robot is dropped
//     from the record), and is given to it when that quota has room again; a writer left with no
//     robot to charge (every quota full, or no room) waits as a whole, matched, and is charged when
//     room is given back (a writer removed, unmatched or narrowed). Either way, a freed place of
//     a robot goes to the writer refused it longest ago;
//   - candidates (waiting ones included): at most `capacity`, kMaxPerParticipant per remote
//     participant, kMaxPartitionEntries robots summed; when they are full, the oldest candidate
//     that is not matched is forgotten to make room (never one that waits), and if every one
//     waits the new writer is refused. A daemon's writer is an unmatched candidate from its
//     discovery to its match, moments later (without security Fast DDS matches it in the same
//     pass of its discovery thread, so no announcement comes between them; with security after
//     access control's check);
//   - a writer naming more than kMaxPartitions partitions is refused at discovery, and forgotten
//     at a QoS change.
// The secure profile grants each identity topics and robots (partitions). Since a quota is per
// robot and topic, an identity spends only the quotas of the topics it may publish, for the
// robots it is granted. That matters in a daemon that watches several topics of a robot: the
// monitor of every robot watches all of them, where the operator's identity, granted hk/params
// for every robot, can fill every robot's hk/params quota but takes no place of a controller's
// hk/state or a plant's hk/pose writers (a controller watches hk/sensors only, a plant
// hk/motors). Within one topic's quota of a robot, the identities granted it share it: the
// monitor's identity, granted hk/health for every robot, can fill every robot's hk/health quota
// in another monitor. Room given back goes to the writer that has waited longest, whoever it is.
// A robot may so have kMaxPerRobot writers on each topic. A writer unmatched by
// every reader is a candidate again with all the robots it names.
// No DDS here: a writer is its 16-byte GUID. Thread-safe: discovery and matching run on Fast
// DDS's threads, admits() on the daemon's. admits() does not allocate. The names of a writer's
// partitions are checked and sorted before the lock is taken.

#include <array>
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
  // Per robot and topic: our daemons have about ten writers a robot in all (plant, controller,
  // operator, monitors), a few of one topic, and a restarted daemon's old ones stay until its
  // lease ends.
  static constexpr int kMaxPerRobot = 32;
  // A fleet of 256 robots writes every topic in 256 partitions: about 3000 entries.
  static constexpr std::size_t kMaxPartitionEntries = 65536;
  // Robots waiting in matched writers' records for a full quota: in all, and per quota.
  static constexpr std::size_t kMaxPendingEntries = 4096;
  static constexpr std::size_t kMaxPendingPerRobot = 32;

  explicit WriterPartitions(std::size_t capacity) : capacity_(capacity) {}

  // A writer of topic `topic` (topic_slot() of topic_names.hpp: the quotas it is charged to)
  // discovered. False when it is not recorded: refused by a bound above, or naming no robot. A
  // known writer (candidate or matched) of the same topic is narrowed instead; one announced on
  // another topic (ours never change topic; Fast DDS takes the new announcement whole and pairs
  // the writer anew) is forgotten and recorded afresh, a candidate of the new topic.
  bool discovered(const WriterGuid& writer, const std::vector<std::string>& partitions,
                  std::uint8_t topic);
  // A QoS change: a known writer's partitions narrow to those also in `partitions` (true); an
  // unknown writer is not recorded (false); a known writer now on another topic is forgotten
  // (false): it admits nothing, even if a reader of the new topic matches it. One step under the
  // lock.
  bool narrowed(const WriterGuid& writer, const std::vector<std::string>& partitions,
                std::uint8_t topic);
  void removed(const WriterGuid& writer);
  // A writer announced on a topic this participant does not record: a known one has moved topic,
  // and is forgotten (counted in topic_moves()); an unknown one changes nothing.
  void announced_elsewhere(const WriterGuid& writer);

  // One of this participant's readers matched, or unmatched, `writer`. A writer is charged while
  // at least one reader matches it; unmatched by all, it is a candidate again.
  void matched(const WriterGuid& writer);
  void unmatched(const WriterGuid& writer);

  // True when `writer` is matched and charged, and `robot` (a robot name) is one of its
  // partitions (charged with it on the writer's topic).
  bool admits(const WriterGuid& writer, std::string_view robot) const;

  // Every count and index agrees with the records, and every bound holds (for tests).
  bool consistent() const;

  std::size_t size() const;          // matched writers charged
  std::size_t most_matched() const;  // the most charged at once so far
  std::size_t candidates() const;    // discovered writers not charged (not matched, or refused)
  // Refusals by a bound: a writer not recorded or not charged, or some of its robots dropped
  // (each writer once for each).
  std::uint64_t refused_writers() const;
  // Known writers announced on another topic than the one they were recorded with, and so
  // forgotten (discovered(), narrowed() or announced_elsewhere()). Ours never change topic: a count
  // here is a peer probing the table, reported beside the refusals.
  std::uint64_t topic_moves() const;
  // For a log line on a sample not admitted: "" while no writer was refused, else a reason it may
  // have (a constant; no lock, no allocation).
  const char* refusal_note() const;

 private:
  using Participant = std::array<std::uint8_t, 12>;
  // A quota: one robot on one topic. Looked up by QuotaRef (no copy of the name).
  struct Quota {
    std::uint8_t topic;
    std::string robot;
    bool operator==(const Quota& o) const { return topic == o.topic && robot == o.robot; }
  };
  struct QuotaRef {
    std::uint8_t topic;
    std::string_view robot;
  };
  struct QuotaLess {
    using is_transparent = void;
    template <typename L, typename R>
    bool operator()(const L& l, const R& r) const {
      return l.topic != r.topic ? l.topic < r.topic
                                : std::string_view(l.robot) < std::string_view(r.robot);
    }
  };
  struct Matched {
    std::vector<std::string> robots;   // sorted: charged, admitted
    std::vector<std::string> pending;  // sorted: named, refused for a full quota, waiting
    int matches = 0;
    std::uint64_t order = 0;  // its key in pending_: when it was charged
    bool refused = false;     // its refusal is counted (once)
    std::uint8_t topic = 0;   // the quotas it is charged to
  };
  struct Candidate {
    std::vector<std::string> robots;  // sorted
    std::uint64_t order = 0;          // in by_age_ (matches == 0) or waiting_ (matches > 0)
    int matches = 0;                  // > 0: matched, waiting for room
    bool refused = false;             // its refusal is counted (once)
    std::uint8_t topic = 0;
  };
  using Candidates = std::map<WriterGuid, Candidate>;
  static Participant participant_of(const WriterGuid& writer);

  // A writer's record (matched or candidate) forgotten, its room given back; removed().
  void forget_locked(const WriterGuid& writer);
  // The topic of a known writer, -1 for an unknown one.
  int topic_of_locked(const WriterGuid& writer) const;
  // `robots`: sorted robot names (robot_names_of()).
  bool narrow_locked(const WriterGuid& writer, const std::vector<std::string>& robots);
  bool add_candidate_locked(const WriterGuid& writer, std::vector<std::string> robots,
                            std::uint8_t topic, int matches, bool refused = false);
  void erase_candidate_locked(Candidates::iterator found);
  // A candidate's matches went from 0 to 1 (it waits) or back (it waits no longer).
  void set_waiting_locked(Candidates::iterator found, bool waiting);
  // Charges a candidate that is matched: true when it became a matched writer.
  bool charge_locked(Candidates::iterator found);
  void erase_matched_locked(std::map<WriterGuid, Matched>::iterator found);
  // A matched writer's pending `robots` wait no longer (their entries are given back).
  void forget_pending_locked(const WriterGuid& writer, std::uint64_t order, std::uint8_t topic,
                             const std::vector<std::string>& robots);
  // Charged robots given back (their entries too): each freed place goes to the matched writer
  // refused that robot longest ago, unless a writer waiting as a whole that names it was refused
  // before (retry_locked() charges that one).
  void release_locked(std::uint8_t topic, const std::vector<std::string>& robots);
  // A writer of `topic` waiting as a whole, refused before `order` and chargeable now (its
  // participant under its bound, the table not full), names `robot`.
  bool waits_longer_for_locked(std::uint8_t topic, const std::string& robot,
                               std::uint64_t order) const;
  // Room was given back: the waiting candidates are charged, longest waiting first, while there
  // is room.
  void retry_locked();
  void refuse() { refused_.fetch_add(1, std::memory_order_relaxed); }

  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::map<WriterGuid, Matched> writers_;
  Candidates candidates_;
  std::map<std::uint64_t, WriterGuid> by_age_;   // candidates not matched, oldest first
  std::map<std::uint64_t, WriterGuid> waiting_;  // candidates matched, longest waiting first
  std::map<Participant, int> matched_of_, candidates_of_;
  std::map<Quota, int, QuotaLess> per_robot_;  // writers charged, per robot and topic
  // Per robot and topic, the matched writers refused it for a full quota, longest waiting first.
  std::map<Quota, std::map<std::uint64_t, WriterGuid>, QuotaLess> pending_;
  std::size_t entries_ = 0;            // charged robots summed over writers_
  std::size_t pending_entries_ = 0;    // pending robots summed over writers_
  std::size_t candidate_entries_ = 0;  // robots summed over candidates_
  std::size_t most_ = 0;
  std::uint64_t next_order_ = 0;
  std::atomic<std::uint64_t> refused_{0};
  std::atomic<std::uint64_t> topic_moves_{0};
};

}  // namespace hk::common
