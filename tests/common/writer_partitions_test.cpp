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

TEST_CASE("a record keeps each robot once, and a writer naming none takes no room",
          "[writer_partitions][hostile]") {
  WriterPartitions table(2);
  CHECK_FALSE(table.discovered(guid(1), {"*", "", "lab-?"}));
  CHECK_FALSE(table.discovered(guid(2), {}));
  CHECK(table.size() == 0);
  CHECK(table.refused_writers() == 0);
  REQUIRE(table.discovered(guid(3), {"b", "a", "b", "b"}));
  REQUIRE(table.discovered(guid(4), {"c"}));
  CHECK(table.admits(guid(3), "a"));
  CHECK(table.admits(guid(3), "b"));
  // A fleet writer narrowed to one of its robots speaks for that one only.
  REQUIRE(table.narrowed(guid(3), {"b", "z"}));
  CHECK_FALSE(table.admits(guid(3), "a"));
  CHECK(table.admits(guid(3), "b"));
  CHECK_FALSE(table.admits(guid(3), "z"));
}

TEST_CASE("a log line on a sample not admitted says when writers were refused",
          "[writer_partitions]") {
  WriterPartitions table(1);
  CHECK(std::string(table.refusal_note()).empty());
  table.discovered(guid(1), {"a"});
  table.discovered(guid(2), {"a"});
  CHECK(table.refused_writers() == 1);
  CHECK(std::string(table.refusal_note()).find("refused by the bounds") != std::string::npos);
}
