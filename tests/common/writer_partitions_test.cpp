// SPDX-License-Identifier: Apache-2.0
#include "hk/common/writer_partitions.hpp"

#include <catch2/catch.hpp>

using hk::common::WriterGuid;
using hk::common::WriterPartitions;

namespace {

// Writer k of remote participant p.
WriterGuid guid(int k, std::uint8_t p = 1) {
  WriterGuid g{};
  g[0] = p;
  g[14] = static_cast<std::uint8_t>(k >> 8);
  g[15] = static_cast<std::uint8_t>(k & 0xff);
  return g;
}

}  // namespace

TEST_CASE("a writer speaks only for the robots of its partitions", "[writer_partitions]") {
  WriterPartitions table(8);
  REQUIRE(table.discovered(guid(1), {"a"}));
  REQUIRE(table.discovered(guid(2), {"b", "c"}));
  CHECK(table.admits(guid(1), "a"));
  CHECK_FALSE(table.admits(guid(1), "b"));  // plant A's writer, a sample keyed B
  CHECK(table.admits(guid(2), "c"));
  CHECK_FALSE(table.admits(guid(2), "a"));
  CHECK_FALSE(table.admits(guid(3), "a"));  // never discovered
}

TEST_CASE("patterns and the default partition speak for no robot", "[writer_partitions]") {
  WriterPartitions table(8);
  table.discovered(guid(1), {"*"});
  table.discovered(guid(2), {"lab-?"});
  table.discovered(guid(3), {""});
  table.discovered(guid(4), {});
  CHECK_FALSE(table.admits(guid(1), "anything"));  // e.g. the monitor's writers of every robot
  CHECK_FALSE(table.admits(guid(2), "lab-1"));
  CHECK_FALSE(table.admits(guid(3), "a"));
  CHECK_FALSE(table.admits(guid(4), "a"));
}

TEST_CASE("a sample's robot must be a robot name", "[writer_partitions]") {
  WriterPartitions table(8);
  table.discovered(guid(1), {"../x", "", std::string(32, 'a'), std::string(31, 'a')});
  CHECK_FALSE(table.admits(guid(1), ""));
  CHECK_FALSE(table.admits(guid(1), "../x"));
  CHECK_FALSE(table.admits(guid(1), std::string(32, 'a')));
  CHECK(table.admits(guid(1), std::string(31, 'a')));
}

TEST_CASE("a matched writer's partitions never widen", "[writer_partitions][hostile]") {
  // Fast DDS reports a set_qos() of a matched writer before access control refuses it, and keeps
  // the match: plant A moving its writer to partition B must not make it speak for B.
  WriterPartitions table(8);
  table.discovered(guid(1), {"a"});
  REQUIRE(table.discovered(guid(1), {"b"}));
  CHECK_FALSE(table.admits(guid(1), "b"));
  CHECK_FALSE(table.admits(guid(1), "a"));
  table.discovered(guid(2), {"a", "c"});
  table.discovered(guid(2), {"a", "b"});
  CHECK(table.admits(guid(2), "a"));
  CHECK_FALSE(table.admits(guid(2), "b"));
  CHECK_FALSE(table.admits(guid(2), "c"));
  // A QoS change narrows a known writer the same way, and never records an unknown one (a writer
  // removed meanwhile, or one of no watched robot moving into one).
  table.discovered(guid(3), {"a", "d"});
  CHECK(table.narrowed(guid(3), {"d", "e"}));
  CHECK(table.admits(guid(3), "d"));
  CHECK_FALSE(table.admits(guid(3), "a"));
  CHECK_FALSE(table.narrowed(guid(4), {"a"}));
  CHECK_FALSE(table.admits(guid(4), "a"));
  CHECK(table.size() == 3);
}

TEST_CASE("the table is bounded, per participant too, and forgets writers that leave",
          "[writer_partitions][hostile]") {
  WriterPartitions table(2);
  REQUIRE(table.discovered(guid(1), {"a"}));
  REQUIRE(table.discovered(guid(2, 2), {"a"}));
  CHECK_FALSE(table.discovered(guid(3), {"a"}));
  CHECK(table.refused_writers() == 1);
  CHECK_FALSE(table.admits(guid(3), "a"));
  table.removed(guid(1));
  CHECK_FALSE(table.admits(guid(1), "a"));
  CHECK(table.discovered(guid(3), {"a"}));
  CHECK(table.size() == 2);

  WriterPartitions large(4096);
  for (int k = 0; k < WriterPartitions::kMaxPerParticipant; ++k) {
    REQUIRE(large.discovered(guid(k, 7), {"r" + std::to_string(k)}));
  }
  // One participant cannot fill the table, whatever robots its writers name.
  CHECK_FALSE(large.discovered(guid(WriterPartitions::kMaxPerParticipant, 7), {"a"}));
  CHECK(large.discovered(guid(1, 8), {"a"}));  // another still gets in
  CHECK_FALSE(large.discovered(
      guid(2, 8), std::vector<std::string>(WriterPartitions::kMaxPartitions + 1, "a")));
  CHECK(large.refused_writers() == 2);
}

TEST_CASE("one robot's writers fill its own quota, never the table other robots need",
          "[writer_partitions][hostile]") {
  // A robot's own identity (the secure profile grants it its partition alone) making writers on
  // many participants: kMaxPerRobot of them are recorded, the rest refused.
  WriterPartitions table(4096);
  const int quota = WriterPartitions::kMaxPerRobot;
  for (int k = 0; k < quota; ++k) {
    REQUIRE(table.discovered(guid(k, static_cast<std::uint8_t>(1 + k % 4)), {"r3"}));
  }
  for (int k = quota; k < 3 * quota; ++k) {
    CHECK_FALSE(table.discovered(guid(k, static_cast<std::uint8_t>(1 + k % 4)), {"r3"}));
  }
  CHECK(table.refused_writers() == 2u * quota);
  CHECK(table.size() == static_cast<std::size_t>(quota));
  // Another robot's plant, later, still gets in.
  REQUIRE(table.discovered(guid(1, 9), {"r4"}));
  CHECK(table.admits(guid(1, 9), "r4"));
  // A fleet writer speaks for its robots that have room; naming a robot twice counts once.
  REQUIRE(table.discovered(guid(2, 9), {"r3", "r5", "r5", "*"}));
  CHECK_FALSE(table.admits(guid(2, 9), "r3"));
  CHECK(table.admits(guid(2, 9), "r5"));
  // A writer that leaves, or narrows, gives its room back.
  table.removed(guid(0, 1));
  REQUIRE(table.discovered(guid(500, 9), {"r3"}));
  CHECK(table.admits(guid(500, 9), "r3"));
  CHECK_FALSE(table.discovered(guid(501, 9), {"r3"}));
  REQUIRE(table.narrowed(guid(1, 2), {"other"}));
  CHECK(table.discovered(guid(501, 9), {"r3"}));
  for (int k = 0; k < quota - 1; ++k) {
    REQUIRE(table.discovered(guid(600 + k, 10), {"r5"}));
  }
  CHECK_FALSE(table.discovered(guid(700, 10), {"r5"}));  // r5's quota holds the fleet writer too
}

TEST_CASE("a log line on a sample not admitted says when writers were refused",
          "[writer_partitions]") {
  WriterPartitions table(1);
  CHECK(table.refusal_note().empty());
  table.discovered(guid(1), {"a"});
  table.discovered(guid(2), {"a"});
  CHECK(table.refusal_note().find("; 1 writers were refused by the bounds") == 0);
}
