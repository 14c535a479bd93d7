// SPDX-License-Identifier: Apache-2.0
#include "hk/common/writer_partitions.hpp"

#include "hk/common/topic_names.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using hk::common::WriterGuid;
using hk::common::WriterPartitions;

namespace {

// The writers' topic where a test does not name one: the quotas are per topic.
const std::uint8_t kTopic = hk::topics::topic_slot(hk::topics::kSensors);

// Writer k of remote participant p.
WriterGuid guid(int k, std::uint8_t p = 1) {
  WriterGuid g{};
  g[0] = p;
  g[14] = static_cast<std::uint8_t>(k >> 8);
  g[15] = static_cast<std::uint8_t>(k & 0xff);
  return g;
}

// Discovered and matched: a writer that admits samples.
bool known(WriterPartitions& table, const WriterGuid& writer,
           const std::vector<std::string>& partitions, std::uint8_t topic = kTopic) {
  const std::size_t before = table.size();
  const bool recorded = table.discovered(writer, partitions, topic);
  table.matched(writer);
  return recorded && table.size() > before;
}

// kMaxPerRobot writers of participant 1 (writers 0, 1, ...) naming `robots`: their quotas full.
void fill_quota(WriterPartitions& table, const std::vector<std::string>& robots,
                std::uint8_t topic = kTopic) {
  for (int k = 0; k < WriterPartitions::kMaxPerRobot; ++k) {
    REQUIRE(known(table, guid(k, 1), robots, topic));
  }
}

}  // namespace

TEST_CASE("a writer speaks only for the robots of its partitions", "[writer_partitions]") {
  WriterPartitions table(8);
  REQUIRE(known(table, guid(1), {"a"}));
  REQUIRE(known(table, guid(2), {"b", "c"}));
  CHECK(table.admits(guid(1), "a"));
  CHECK_FALSE(table.admits(guid(1), "b"));  // plant A's writer, a sample keyed B
  CHECK(table.admits(guid(2), "c"));
  CHECK_FALSE(table.admits(guid(2), "a"));
  CHECK_FALSE(table.admits(guid(3), "a"));  // never discovered
}

TEST_CASE("a writer admits samples only while a reader matches it",
          "[writer_partitions][hostile]") {
  // Discovery reports writers that access control will refuse: they never match.
  WriterPartitions table(8);
  REQUIRE(table.discovered(guid(1), {"a"}, kTopic));
  CHECK_FALSE(table.admits(guid(1), "a"));
  CHECK(table.candidates() == 1);
  CHECK(table.size() == 0);
  table.matched(guid(1));
  CHECK(table.admits(guid(1), "a"));
  CHECK(table.candidates() == 0);
  // Two readers of the participant match it; one unmatching leaves it charged.
  table.matched(guid(1));
  table.unmatched(guid(1));
  CHECK(table.admits(guid(1), "a"));
  table.unmatched(guid(1));
  CHECK_FALSE(table.admits(guid(1), "a"));
  CHECK(table.candidates() == 1);  // kept with its partitions: it may match again
  table.matched(guid(1));
  CHECK(table.admits(guid(1), "a"));
  table.removed(guid(1));
  CHECK_FALSE(table.admits(guid(1), "a"));
  CHECK(table.size() + table.candidates() == 0);
  CHECK(table.most_matched() == 1);
}

TEST_CASE("a match of a writer that discovery did not record is ignored", "[writer_partitions]") {
  // Fast DDS 2.9.1 reports the discovery first; a writer of no watched robot, or refused, is
  // matched by readers of every partition (the monitor's "*") and must take no room.
  WriterPartitions table(8);
  table.matched(guid(1));
  CHECK_FALSE(table.admits(guid(1), "a"));
  CHECK(table.size() + table.candidates() == 0);
  CHECK_FALSE(table.discovered(guid(2), {"*"}, kTopic));
  table.matched(guid(2));
  CHECK(table.size() + table.candidates() == 0);
  table.unmatched(guid(2));
  CHECK(table.refused_writers() == 0);
}

TEST_CASE("patterns and the default partition speak for no robot", "[writer_partitions]") {
  WriterPartitions table(8);
  known(table, guid(1), {"*"});
  known(table, guid(2), {"lab-?"});
  known(table, guid(3), {""});
  known(table, guid(4), {});
  CHECK_FALSE(table.admits(guid(1), "anything"));  // e.g. the monitor's writers of every robot
  CHECK_FALSE(table.admits(guid(2), "lab-1"));
  CHECK_FALSE(table.admits(guid(3), "a"));
  CHECK_FALSE(table.admits(guid(4), "a"));
}

TEST_CASE("a sample's robot must be a robot name", "[writer_partitions]") {
  WriterPartitions table(8);
  known(table, guid(1), {"../x", "", std::string(32, 'a'), std::string(31, 'a')});
  CHECK_FALSE(table.admits(guid(1), ""));
  CHECK_FALSE(table.admits(guid(1), "../x"));
  CHECK_FALSE(table.admits(guid(1), std::string(32, 'a')));
  CHECK(table.admits(guid(1), std::string(31, 'a')));
}

TEST_CASE("a matched writer's partitions never widen", "[writer_partitions][hostile]") {
  // Fast DDS reports a set_qos() of a matched writer before access control refuses it, and keeps
  // the match: plant A moving its writer to partition B must not make it speak for B.
  WriterPartitions table(8);
  known(table, guid(1), {"a"});
  REQUIRE(table.discovered(guid(1), {"b"}, kTopic));
  CHECK_FALSE(table.admits(guid(1), "b"));
  CHECK_FALSE(table.admits(guid(1), "a"));
  known(table, guid(2), {"a", "c"});
  table.discovered(guid(2), {"a", "b"}, kTopic);
  CHECK(table.admits(guid(2), "a"));
  CHECK_FALSE(table.admits(guid(2), "b"));
  CHECK_FALSE(table.admits(guid(2), "c"));
  // A QoS change narrows a known writer the same way, and never records an unknown one (a writer
  // removed meanwhile, or one of no watched robot moving into one).
  known(table, guid(3), {"a", "d"});
  CHECK(table.narrowed(guid(3), {"d", "e"}, kTopic));
  CHECK(table.admits(guid(3), "d"));
  CHECK_FALSE(table.admits(guid(3), "a"));
  CHECK_FALSE(table.narrowed(guid(4), {"a"}, kTopic));
  CHECK_FALSE(table.admits(guid(4), "a"));
  CHECK(table.size() == 2);  // guid(1), narrowed to no robot, is forgotten
  // A candidate narrows before its match as well.
  REQUIRE(table.discovered(guid(5), {"a", "b"}, kTopic));
  CHECK(table.narrowed(guid(5), {"b"}, kTopic));
  table.matched(guid(5));
  CHECK(table.admits(guid(5), "b"));
  CHECK_FALSE(table.admits(guid(5), "a"));
}

TEST_CASE("the table is bounded, per participant too, and forgets writers that leave",
          "[writer_partitions][hostile]") {
  WriterPartitions table(2);
  REQUIRE(known(table, guid(1), {"a"}));
  REQUIRE(known(table, guid(2, 2), {"b"}));
  table.discovered(guid(3), {"c"}, kTopic);
  table.matched(guid(3));
  CHECK(table.refused_writers() == 1);
  CHECK_FALSE(table.admits(guid(3), "c"));
  CHECK(table.candidates() == 1);  // matched, waiting for room
  table.removed(guid(1));
  CHECK_FALSE(table.admits(guid(1), "a"));
  CHECK(table.admits(guid(3), "c"));  // charged as room came back
  CHECK(table.size() == 2);
  CHECK(table.refused_writers() == 1);

  WriterPartitions large(4096);
  for (int k = 0; k < WriterPartitions::kMaxPerParticipant; ++k) {
    REQUIRE(known(large, guid(k, 7), {"r" + std::to_string(k)}));
  }
  // One participant cannot fill the table, whatever robots its writers name.
  large.discovered(guid(WriterPartitions::kMaxPerParticipant, 7), {"a"}, kTopic);
  large.matched(guid(WriterPartitions::kMaxPerParticipant, 7));
  CHECK_FALSE(large.admits(guid(WriterPartitions::kMaxPerParticipant, 7), "a"));
  REQUIRE(known(large, guid(1, 8), {"a"}));  // another still gets in
  CHECK(large.admits(guid(1, 8), "a"));
  CHECK_FALSE(large.discovered(
      guid(2, 8), std::vector<std::string>(WriterPartitions::kMaxPartitions + 1, "a"), kTopic));
  CHECK(large.refused_writers() == 2);
}

TEST_CASE("writers that never match take no robot's room", "[writer_partitions][hostile]") {
  // With the secure profile an identity announces writers in every robot's partition: access
  // control refuses their pairing, so they stay candidates, charged to no robot.
  WriterPartitions table(4096);
  for (std::uint8_t p = 9; p < 13; ++p) {
    for (int k = 0; k < WriterPartitions::kMaxPerParticipant; ++k) {
      table.discovered(guid(k, p), {"a", "b", "c", "x"}, kTopic);
    }
  }
  CHECK(table.candidates() == 4096);
  CHECK(table.size() == 0);
  // Every robot's whole quota is still there for writers that match.
  for (int k = 0; k < WriterPartitions::kMaxPerRobot; ++k) {
    const WriterGuid w = guid(k, static_cast<std::uint8_t>(20 + k));
    REQUIRE(known(table, w, {"a"}));
    CHECK(table.admits(w, "a"));
  }
  CHECK(table.size() == std::size_t(WriterPartitions::kMaxPerRobot));
}

TEST_CASE("a writer narrowed to no robot is forgotten and keeps no room",
          "[writer_partitions][hostile]") {
  // Matched in robot a's partition, then moved to "*" (Fast DDS keeps the match): over and over,
  // such writers would fill the table while admitting nothing.
  WriterPartitions table(2);
  REQUIRE(known(table, guid(1), {"a"}));
  CHECK(table.narrowed(guid(1), {"*"}, kTopic));
  CHECK(table.size() == 0);
  table.unmatched(guid(1));  // its match ends later: nothing to undo
  REQUIRE(known(table, guid(2), {"b"}));
  REQUIRE(known(table, guid(3), {"c"}));
  CHECK(table.size() == 2);
  CHECK(table.refused_writers() == 0);
}

TEST_CASE("a robot's matched writers are bounded, and only that robot's",
          "[writer_partitions][hostile]") {
  WriterPartitions table(4096);
  fill_quota(table, {"a"});
  CHECK(table.refused_writers() == 0);
  // A robot's quota is full: a fleet writer naming it and another speaks for the other only.
  REQUIRE(known(table, guid(1, 2), {"a", "b"}));
  CHECK_FALSE(table.admits(guid(1, 2), "a"));
  CHECK(table.admits(guid(1, 2), "b"));
  CHECK(table.refused_writers() == 1);
  table.discovered(guid(2, 2), {"a"}, kTopic);
  table.matched(guid(2, 2));
  CHECK_FALSE(table.admits(guid(2, 2), "a"));
  CHECK(table.refused_writers() == 2);
  // A writer of the robot that leaves makes room: first for the matched writer refused that
  // robot longest ago, then for the writer waiting as a whole.
  table.removed(guid(0, 1));
  CHECK(table.admits(guid(1, 2), "a"));
  CHECK_FALSE(table.admits(guid(2, 2), "a"));
  // And one that unmatches.
  table.unmatched(guid(1, 1));
  CHECK(table.admits(guid(2, 2), "a"));
  // Narrowing a writer away from a robot gives its room back.
  table.discovered(guid(5, 2), {"a"}, kTopic);
  table.matched(guid(5, 2));
  CHECK_FALSE(table.admits(guid(5, 2), "a"));
  table.narrowed(guid(2, 1), {"z"}, kTopic);
  CHECK(table.admits(guid(5, 2), "a"));
}

TEST_CASE("a robot's quota is per topic: writers of one topic take no place of another's",
          "[writer_partitions][hostile]") {
  // In a daemon that watches several topics (the monitor of every robot), an identity granted
  // one topic for every robot (the operator's hk/params) fills every robot's quota on that topic;
  // a restarted controller's hk/state writer is still charged.
  const std::uint8_t params = hk::topics::topic_slot(hk::topics::kParams);
  const std::uint8_t state = hk::topics::topic_slot(hk::topics::kState);
  REQUIRE(params != state);
  WriterPartitions table(4096);
  fill_quota(table, {"a", "b"}, params);
  REQUIRE(table.discovered(guid(0, 2), {"a"}, params));
  table.matched(guid(0, 2));
  CHECK_FALSE(table.admits(guid(0, 2), "a"));  // a's hk/params quota is full
  CHECK(table.refused_writers() == 1);
  REQUIRE(table.discovered(guid(0, 3), {"a"}, state));
  table.matched(guid(0, 3));
  CHECK(table.admits(guid(0, 3), "a"));
  CHECK(table.refused_writers() == 1);
  // Up to its own quota: the 33rd writer of a's hk/state waits.
  for (int k = 1; k < WriterPartitions::kMaxPerRobot; ++k) {
    REQUIRE(table.discovered(guid(k, 3), {"a"}, state));
    table.matched(guid(k, 3));
  }
  REQUIRE(table.discovered(guid(40, 3), {"a"}, state));
  table.matched(guid(40, 3));
  CHECK_FALSE(table.admits(guid(40, 3), "a"));
  // A place freed on one topic goes to a writer waiting on that topic, never on another.
  table.removed(guid(5, 1));
  CHECK(table.admits(guid(0, 2), "a"));
  CHECK_FALSE(table.admits(guid(40, 3), "a"));
  table.removed(guid(5, 3));
  CHECK(table.admits(guid(40, 3), "a"));
  // A writer waiting for one robot in its record is likewise given only its own topic's place.
  REQUIRE(table.discovered(guid(1, 2), {"a", "c"}, params));
  table.matched(guid(1, 2));
  CHECK(table.admits(guid(1, 2), "c"));
  CHECK_FALSE(table.admits(guid(1, 2), "a"));
  table.removed(guid(6, 3));
  CHECK_FALSE(table.admits(guid(1, 2), "a"));
  table.removed(guid(6, 1));
  CHECK(table.admits(guid(1, 2), "a"));
  // Unmatched and matched again, a writer keeps its topic.
  table.unmatched(guid(1, 2));
  table.matched(guid(1, 2));
  CHECK(table.admits(guid(1, 2), "c"));
  CHECK(table.consistent());
}

TEST_CASE("a writer announced on another topic is forgotten, its place given back",
          "[writer_partitions][hostile]") {
  // Fast DDS takes a re-announced writer whole, on a new topic too, and pairs it anew: a writer
  // charged on one topic must not be admitted on another while it is counted in the first.
  const std::uint8_t params = hk::topics::topic_slot(hk::topics::kParams);
  const std::uint8_t state = hk::topics::topic_slot(hk::topics::kState);
  WriterPartitions table(4096);
  fill_quota(table, {"a"}, params);
  REQUIRE(table.discovered(guid(0, 2), {"a"}, params));
  table.matched(guid(0, 2));
  CHECK_FALSE(table.admits(guid(0, 2), "a"));
  // A QoS change to another topic: forgotten, and a match on the new topic admits nothing.
  CHECK(table.topic_moves() == 0);
  CHECK_FALSE(table.narrowed(guid(0, 1), {"a"}, state));
  CHECK(table.topic_moves() == 1);
  CHECK_FALSE(table.admits(guid(0, 1), "a"));
  table.matched(guid(0, 1));
  CHECK_FALSE(table.admits(guid(0, 1), "a"));
  CHECK(table.admits(guid(0, 2), "a"));  // its hk/params place was given back
  // A new announcement on another topic: recorded afresh, charged on the new topic's match.
  CHECK(table.discovered(guid(1, 1), {"a"}, state));
  CHECK(table.topic_moves() == 2);
  CHECK_FALSE(table.admits(guid(1, 1), "a"));
  table.matched(guid(1, 1));
  CHECK(table.admits(guid(1, 1), "a"));
  // The old topic's reader unmatching it changes nothing.
  table.unmatched(guid(1, 1));
  table.matched(guid(1, 1));
  CHECK(table.admits(guid(1, 1), "a"));
  CHECK(table.size() == WriterPartitions::kMaxPerRobot);  // 30 + (0, 2) on hk/params, (1, 1)
  CHECK(table.topic_moves() == 2);      // a re-announcement on its own topic is no move
  CHECK(table.refused_writers() == 1);  // (0, 2) for the full quota; a move is no refusal
  CHECK(table.consistent());
}

TEST_CASE("the wire contract's topics have their own slots", "[writer_partitions]") {
  using hk::topics::topic_slot;
  const char* all[] = {hk::topics::kSensors, hk::topics::kMotors,       hk::topics::kState,
                       hk::topics::kParams,  hk::topics::kParamStatus,  hk::topics::kPose,
                       hk::topics::kHealth,  hk::topics::kMonitorReport};
  std::vector<int> slots;
  for (const char* t : all) slots.push_back(topic_slot(t));
  for (std::size_t i = 0; i < slots.size(); ++i) CHECK(slots[i] == static_cast<int>(i));
  CHECK(topic_slot("hk/other") == 8);
  CHECK(topic_slot("") == 8);
}

TEST_CASE("a robot refused a writer for a full quota is given to it when room comes back",
          "[writer_partitions][hostile]") {
  WriterPartitions table(4096);
  fill_quota(table, {"a"});
  // Two fleet writers of robots a and b, and a and c: robot a's 32 writers came first.
  REQUIRE(known(table, guid(1, 2), {"a", "b"}));
  REQUIRE(known(table, guid(2, 2), {"a", "c"}));
  CHECK_FALSE(table.admits(guid(1, 2), "a"));
  CHECK(table.admits(guid(1, 2), "b"));
  // The second is narrowed away from a: it no longer waits for it.
  CHECK(table.narrowed(guid(2, 2), {"c"}, kTopic));
  table.removed(guid(0, 1));
  CHECK(table.admits(guid(1, 2), "a"));
  CHECK(table.admits(guid(1, 2), "b"));
  table.removed(guid(3, 1));
  CHECK_FALSE(table.admits(guid(2, 2), "a"));
  CHECK(table.admits(guid(2, 2), "c"));
  // Unmatched by every reader and matched again, a writer is charged with all it names.
  table.unmatched(guid(1, 2));
  CHECK_FALSE(table.admits(guid(1, 2), "a"));
  table.matched(guid(1, 2));
  CHECK(table.admits(guid(1, 2), "a"));
  CHECK(table.admits(guid(1, 2), "b"));
  // A writer that leaves while it waits for a robot is not given it, and its wait is gone.
  REQUIRE(known(table, guid(40, 1), {"a"}));  // a's quota full again
  REQUIRE(known(table, guid(3, 2), {"a", "d"}));
  CHECK_FALSE(table.admits(guid(3, 2), "a"));
  table.removed(guid(3, 2));
  table.removed(guid(4, 1));
  REQUIRE(known(table, guid(7, 2), {"a"}));
  CHECK(table.admits(guid(7, 2), "a"));
  // One narrowed to robots it waits for only waits as a whole, matched.
  REQUIRE(known(table, guid(8, 2), {"a", "e"}));
  CHECK_FALSE(table.admits(guid(8, 2), "a"));
  CHECK(table.narrowed(guid(8, 2), {"a"}, kTopic));
  CHECK_FALSE(table.admits(guid(8, 2), "e"));
  CHECK(table.consistent());
  table.removed(guid(5, 1));
  CHECK(table.admits(guid(8, 2), "a"));
  CHECK_FALSE(known(table, guid(9, 2), {"a"}));
  CHECK(table.refused_writers() == 5);  // (1, 2), (2, 2), (3, 2), (8, 2) and (9, 2), once each
  CHECK(table.consistent());
}

TEST_CASE("a freed place goes to the writer refused it longest ago, of either kind",
          "[writer_partitions][hostile]") {
  WriterPartitions table(4096);
  fill_quota(table, {"a"});
  // A restarted plant's new writer waits for robot a as a whole; then a peer granted a and x
  // adds writers naming both, charged x and waiting for a.
  CHECK_FALSE(known(table, guid(0, 3), {"a"}));
  for (int k = 0; k < 4; ++k) REQUIRE(known(table, guid(k, 4), {"a", "x"}));
  table.removed(guid(0, 1));
  CHECK(table.admits(guid(0, 3), "a"));
  for (int k = 0; k < 4; ++k) CHECK_FALSE(table.admits(guid(k, 4), "a"));
  // The next place goes to the first of the peer's writers, before a later plain writer.
  CHECK_FALSE(known(table, guid(1, 3), {"a"}));
  table.removed(guid(1, 1));
  CHECK(table.admits(guid(0, 4), "a"));
  CHECK_FALSE(table.admits(guid(1, 3), "a"));
  // A writer unmatched while it waits for a robot is a candidate with it again.
  table.unmatched(guid(1, 4));
  table.removed(guid(2, 1));
  CHECK(table.admits(guid(2, 4), "a"));
  table.matched(guid(1, 4));
  CHECK(table.admits(guid(1, 4), "x"));
  CHECK_FALSE(table.admits(guid(1, 4), "a"));
  table.removed(guid(3, 1));
  CHECK(table.admits(guid(3, 4), "a"));
  table.removed(guid(4, 1));
  CHECK(table.admits(guid(1, 3), "a"));
  table.removed(guid(5, 1));
  CHECK(table.admits(guid(1, 4), "a"));
  CHECK(table.consistent());
}

TEST_CASE("robots waiting in writers' records are bounded and block no charge",
          "[writer_partitions][hostile]") {
  WriterPartitions table(4096);
  // 128 robots' quotas full.
  std::vector<std::string> full;
  for (int r = 0; r < 128; ++r) full.push_back("r" + std::to_string(r));
  fill_quota(table, full);
  // Rounds of a peer's writers naming every full robot and one free robot each, which then
  // leave: no room is lost, the waits stay bounded, and a new writer is charged.
  for (int round = 0; round < 3; ++round) {
    for (int k = 0; k < 100; ++k) {
      std::vector<std::string> names = full;
      names.push_back("free" + std::to_string(k));
      REQUIRE(known(table, guid(k, static_cast<std::uint8_t>(10 + round)), names));
    }
    CHECK(table.consistent());
    for (int k = 0; k < 100; ++k) table.removed(guid(k, static_cast<std::uint8_t>(10 + round)));
  }
  CHECK(table.consistent());
  // Waits beyond their bounds: at most 32 writers for a robot, 4096 in all.
  for (int k = 0; k < 200; ++k) {
    std::vector<std::string> names = full;
    names.push_back("more" + std::to_string(k));
    REQUIRE(known(table, guid(k, 20), names));
  }
  CHECK(table.consistent());
  REQUIRE(known(table, guid(0, 21), {"a-new-robot"}));
  // The first place freed in r0 goes to the writer that waits longest for it.
  table.removed(guid(0, 1));
  CHECK(table.admits(guid(0, 20), "r0"));
  CHECK_FALSE(table.admits(guid(40, 20), "r0"));
  CHECK(table.consistent());
}

TEST_CASE("candidates are bounded, per participant too, and the oldest go first",
          "[writer_partitions][hostile]") {
  WriterPartitions table(8);
  for (int k = 0; k < 100; ++k) table.discovered(guid(k, 3), {"a"}, kTopic);
  CHECK(table.candidates() == 8);
  CHECK(table.refused_writers() == 92);
  table.matched(guid(99, 3));
  CHECK(table.admits(guid(99, 3), "a"));
  table.matched(guid(0, 3));
  CHECK_FALSE(table.admits(guid(0, 3), "a"));
  // A daemon's writer is matched in the same pass of Fast DDS's discovery thread as its
  // discovery: a flood before or after it changes nothing.
  REQUIRE(known(table, guid(1, 2), {"a"}));
  for (int k = 100; k < 200; ++k) table.discovered(guid(k, 3), {"a"}, kTopic);
  CHECK(table.admits(guid(1, 2), "a"));
  // One participant holds at most kMaxPerParticipant candidates.
  WriterPartitions large(4096);
  for (int k = 0; k < WriterPartitions::kMaxPerParticipant; ++k) {
    REQUIRE(large.discovered(guid(k, 5), {"a"}, kTopic));
  }
  CHECK_FALSE(large.discovered(guid(WriterPartitions::kMaxPerParticipant, 5), {"a"}, kTopic));
  CHECK(large.discovered(guid(0, 6), {"a"}, kTopic));
  CHECK(large.refused_writers() == 1);
}

TEST_CASE("a matched writer waiting for room is never forgotten for a new candidate",
          "[writer_partitions][hostile]") {
  WriterPartitions table(2);
  REQUIRE(known(table, guid(1), {"a"}));
  REQUIRE(known(table, guid(2, 2), {"b"}));
  REQUIRE(table.discovered(guid(3, 3), {"c"}, kTopic));
  table.matched(guid(3, 3));  // no room: it waits
  CHECK(table.refused_writers() == 1);
  for (int k = 0; k < 50; ++k)
    table.discovered(guid(k, 9), {"c"}, kTopic);  // a flood that never matches
  CHECK(table.candidates() == 2);
  table.removed(guid(1));
  CHECK(table.admits(guid(3, 3), "c"));
  // With every candidate waiting, a new one is refused rather than one of them forgotten.
  WriterPartitions full(1);
  REQUIRE(known(full, guid(1), {"a"}));
  full.discovered(guid(2, 2), {"b"}, kTopic);
  full.matched(guid(2, 2));
  CHECK_FALSE(full.discovered(guid(3, 3), {"c"}, kTopic));
  full.removed(guid(1));
  CHECK(full.admits(guid(2, 2), "b"));
}

TEST_CASE("candidates are bounded in robots too", "[writer_partitions][hostile]") {
  // 1024 partitions a writer: 64 such candidates hold kMaxPartitionEntries names.
  std::vector<std::string> many;
  for (int i = 0; i < 1024; ++i) many.push_back("r" + std::to_string(i));
  WriterPartitions table(4096);
  for (int k = 0; k < 65; ++k)
    table.discovered(guid(0, static_cast<std::uint8_t>(k + 1)), many, kTopic);
  CHECK(table.candidates() == 64);
  CHECK(table.refused_writers() == 1);
  // A QoS change naming more partitions than any writer may is not a narrowing to them.
  CHECK(table.narrowed(guid(0, 65), std::vector<std::string>(2000, "r1"), kTopic));
  CHECK(table.candidates() == 63);
}

TEST_CASE("a record keeps each robot once, and a writer naming none takes no room",
          "[writer_partitions][hostile]") {
  WriterPartitions table(2);
  CHECK_FALSE(table.discovered(guid(1), {"*", "", "lab-?"}, kTopic));
  CHECK_FALSE(table.discovered(guid(2), {}, kTopic));
  CHECK(table.size() + table.candidates() == 0);
  CHECK(table.refused_writers() == 0);
  REQUIRE(known(table, guid(3), {"b", "a", "b", "b"}));
  REQUIRE(known(table, guid(4), {"c"}));
  CHECK(table.admits(guid(3), "a"));
  CHECK(table.admits(guid(3), "b"));
  // A fleet writer narrowed to one of its robots speaks for that one only.
  REQUIRE(table.narrowed(guid(3), {"b", "z"}, kTopic));
  CHECK_FALSE(table.admits(guid(3), "a"));
  CHECK(table.admits(guid(3), "b"));
  CHECK_FALSE(table.admits(guid(3), "z"));
}

TEST_CASE("a log line on a sample not admitted says when writers were refused",
          "[writer_partitions]") {
  WriterPartitions table(1);
  CHECK(std::string(table.refusal_note()).empty());
  known(table, guid(1), {"a"});
  known(table, guid(2), {"a"});
  CHECK(table.refused_writers() == 1);
  CHECK(std::string(table.refusal_note()).find("refused by the bounds") != std::string::npos);
  CHECK(std::string(table.refusal_note()).find("another topic") == std::string::npos);
}

TEST_CASE("a log line on a sample not admitted says when a writer moved topic",
          "[writer_partitions][hostile]") {
  const std::uint8_t params = hk::topics::topic_slot(hk::topics::kParams);
  const std::uint8_t state = hk::topics::topic_slot(hk::topics::kState);
  WriterPartitions table(8);
  REQUIRE(table.discovered(guid(1), {"a"}, params));
  table.matched(guid(1));
  CHECK_FALSE(table.narrowed(guid(1), {"a"}, state));
  const std::string note = table.refusal_note();
  CHECK(note.find("another topic") != std::string::npos);
  CHECK(note.find("refused by the bounds") == std::string::npos);
  CHECK(table.refused_writers() == 0);
  CHECK(table.topic_moves() == 1);
  // Announced on a topic the daemon does not record: a known writer is forgotten and counted, an
  // unknown one (any writer of another topic on the domain) is not.
  REQUIRE(table.discovered(guid(2), {"a"}, params));
  table.matched(guid(2));
  REQUIRE(table.admits(guid(2), "a"));
  table.announced_elsewhere(guid(2));
  CHECK_FALSE(table.admits(guid(2), "a"));
  CHECK(table.topic_moves() == 2);
  table.announced_elsewhere(guid(3));
  CHECK(table.topic_moves() == 2);
  CHECK(table.size() == 0);
  CHECK(table.consistent());
}

TEST_CASE("a waiting writer its own participant holds back keeps no robot's place from others",
          "[writer_partitions][hostile]") {
  WriterPartitions table(4096);
  fill_quota(table, {"a"});
  // Participant 9 fills its own bound with writers of other robots, then one more names a: it
  // waits, and its participant's bound keeps it from being charged whatever is freed.
  for (int k = 0; k < WriterPartitions::kMaxPerParticipant; ++k) {
    REQUIRE(known(table, guid(k, 9), {"z" + std::to_string(k / WriterPartitions::kMaxPerRobot)}));
  }
  CHECK_FALSE(known(table, guid(2000, 9), {"a"}));
  // A fleet writer refused a later, charged for b.
  REQUIRE(known(table, guid(0, 2), {"a", "b"}));
  CHECK_FALSE(table.admits(guid(0, 2), "a"));
  table.removed(guid(0, 1));
  CHECK(table.admits(guid(0, 2), "a"));
  CHECK_FALSE(table.admits(guid(2000, 9), "a"));
  CHECK(table.consistent());
}
