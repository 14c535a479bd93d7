#include "hk/common/writer_partitions.hpp"

#include <catch2/catch.hpp>

using hk::common::WriterGuid;
using hk::common::WriterPartitions;

namespace {

WriterGuid guid(std::uint8_t k) {
  WriterGuid g{};
  g[0] = 1;
  g[15] = k;
  return g;
}

}  // namespace

TEST_CASE("a writer speaks only for the robots of its partitions", "[writer_partitions]") {
  WriterPartitions table(8);
  REQUIRE(table.discovered(guid(1), "hk/sensors", {"a"}));
  REQUIRE(table.discovered(guid(2), "hk/sensors", {"b", "c"}));
  CHECK(table.admits(guid(1), "a"));
  CHECK_FALSE(table.admits(guid(1), "b"));  // plant A's writer, a sample keyed B
  CHECK(table.admits(guid(2), "c"));
  CHECK_FALSE(table.admits(guid(2), "a"));
  CHECK_FALSE(table.admits(guid(3), "a"));  // never discovered
}

TEST_CASE("partitions are patterns, the default partition matches no robot",
          "[writer_partitions]") {
  WriterPartitions table(8);
  table.discovered(guid(1), "hk/sensors", {"*"});
  table.discovered(guid(2), "hk/sensors", {"lab-?"});
  table.discovered(guid(3), "hk/sensors", {""});
  table.discovered(guid(4), "hk/sensors", {});
  CHECK(table.admits(guid(1), "anything"));
  CHECK(table.admits(guid(2), "lab-1"));
  CHECK_FALSE(table.admits(guid(2), "lab-12"));
  CHECK_FALSE(table.admits(guid(3), "a"));
  CHECK_FALSE(table.admits(guid(4), "a"));
}

TEST_CASE("a sample's robot must be a robot name", "[writer_partitions]") {
  WriterPartitions table(8);
  table.discovered(guid(1), "hk/sensors", {"*"});
  CHECK_FALSE(table.admits(guid(1), ""));
  CHECK_FALSE(table.admits(guid(1), "../x"));
  CHECK_FALSE(table.admits(guid(1), std::string(32, 'a')));
  CHECK(table.admits(guid(1), std::string(31, 'a')));
}

TEST_CASE("the table is bounded and forgets writers that leave", "[writer_partitions]") {
  WriterPartitions table(2);
  REQUIRE(table.discovered(guid(1), "hk/sensors", {"a"}));
  REQUIRE(table.discovered(guid(2), "hk/sensors", {"a"}));
  CHECK_FALSE(table.discovered(guid(3), "hk/sensors", {"a"}));
  CHECK(table.refused_writers() == 1);
  CHECK_FALSE(table.admits(guid(3), "a"));
  REQUIRE(
      table.discovered(guid(2), "hk/sensors", {"b"}));  // a known writer's QoS changed: not refused
  CHECK(table.admits(guid(2), "b"));
  CHECK_FALSE(table.admits(guid(2), "a"));
  table.removed(guid(1));
  CHECK_FALSE(table.admits(guid(1), "a"));
  CHECK(table.discovered(guid(3), "hk/sensors", {"a"}));
  CHECK(table.size() == 2);
}

TEST_CASE("writers of one topic for one robot are counted", "[writer_partitions]") {
  WriterPartitions table(8);
  table.discovered(guid(1), "hk/motors", {"a"});
  table.discovered(guid(2), "hk/motors", {"*"});
  table.discovered(guid(3), "hk/motors", {"b"});
  table.discovered(guid(4), "hk/sensors", {"a"});
  CHECK(table.writers_for("hk/motors", "a") == 2);  // a second controller, and one of every robot
  CHECK(table.writers_for("hk/motors", "b") == 2);
  CHECK(table.writers_for("hk/motors", "c") == 1);
  CHECK(table.writers_for("hk/sensors", "a") == 1);
  CHECK(table.writers_for("hk/state", "a") == 0);
  CHECK(table.writers_for("hk/motors", "../a") == 0);
  table.removed(guid(2));
  CHECK(table.writers_for("hk/motors", "a") == 1);
}
