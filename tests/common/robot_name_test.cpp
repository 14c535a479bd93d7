// SPDX-License-Identifier: Apache-2.0
#include "hk/common/robot_name.hpp"

#include <catch2/catch.hpp>
#include <stdexcept>
#include <string>

using hk::common::is_robot_name;
using hk::common::log_excerpt;
using hk::common::robot_directory;
using hk::common::robot_name_problem;

TEST_CASE("robot names are identifiers of 1 to 31 characters", "[robot_name]") {
  for (const char* ok : {"a", "rob", "sphere-1", "Wheeled_2", "0", "-", "_x-Y9"}) {
    INFO(ok);
    CHECK(is_robot_name(ok));
  }
  CHECK(is_robot_name(std::string(31, 'r')));
  CHECK(robot_name_problem(std::string(32, 'r')) == "longer than 31 characters (32)");
  CHECK(robot_name_problem("") == "empty");
  // What the attack of issue 12 sent, and path components.
  const std::string hostile[] = {"a'\nsystem 'id > /tmp/x'\n#",
                                 "../../X",
                                 "..",
                                 ".",
                                 "a/b",
                                 "a b",
                                 "a\\b",
                                 "a;b",
                                 "$(id)",
                                 "`id`",
                                 "a\x7f",
                                 "r\xc3\xa9",
                                 std::string("a\0b", 3)};
  for (const auto& bad : hostile) {
    INFO(log_excerpt(bad));
    CHECK_FALSE(is_robot_name(bad));
  }
  CHECK(robot_name_problem("ab'c") == "character 3 is not one of A-Z a-z 0-9 _ -");
}

TEST_CASE("robot_directory joins only robot names under the root", "[robot_name]") {
  CHECK(robot_directory("out/monitor", "rob-1") == "out/monitor/rob-1");
  CHECK_THROWS_AS(robot_directory("out", "../../X"), std::invalid_argument);
  CHECK_THROWS_AS(robot_directory("out", ".."), std::invalid_argument);
  CHECK_THROWS_AS(robot_directory("out", ""), std::invalid_argument);
  CHECK_THROWS_AS(robot_directory("out", "a/b"), std::invalid_argument);
}

TEST_CASE("log_excerpt escapes control bytes and cuts long text", "[robot_name]") {
  CHECK(log_excerpt("plain") == "plain");
  CHECK(log_excerpt("a'\nb") == "a'\\x0ab");
  CHECK(log_excerpt("\x1b[2J") == "\\x1b[2J");
  CHECK(log_excerpt("back\\slash") == "back\\x5cslash");
  CHECK(log_excerpt(std::string(10'000'000, 'z'), 8) == "zzzzzzzz... (10000000 bytes)");
}
