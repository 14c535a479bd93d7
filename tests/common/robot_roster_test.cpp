// SPDX-License-Identifier: Apache-2.0
// --robots: a list or PREFIX:N, every name a robot name, each once, at most kMaxFleetRobots.
#include "hk/common/robot_roster.hpp"

#include <catch2/catch.hpp>

using hk::common::RobotRoster;

namespace {
std::string problem(const std::string& text) {
  RobotRoster roster;
  return RobotRoster::parse(text, roster);
}
}  // namespace

TEST_CASE("A robot list is sorted and each robot is found by name", "[roster]") {
  RobotRoster roster;
  REQUIRE(RobotRoster::parse("lab-2,lab-1,b_0", roster).empty());
  REQUIRE(roster.size() == 3);
  CHECK(roster.name(0) == "b_0");
  CHECK(roster.name(1) == "lab-1");
  CHECK(roster.index_of("lab-2") == 2);
  CHECK(roster.index_of("lab-3") == -1);
  CHECK(roster.index_of("") == -1);
  CHECK(roster.partitions() == "b_0,lab-1,lab-2");
  CHECK(roster.label() == "fleet of 3");
}

TEST_CASE("PREFIX:N numbers its robots with as many digits as N - 1 has", "[roster]") {
  RobotRoster roster;
  REQUIRE(RobotRoster::parse("fleet:100", roster).empty());
  REQUIRE(roster.size() == 100);
  CHECK(roster.name(0) == "fleet-00");
  CHECK(roster.name(99) == "fleet-99");
  CHECK(roster.index_of("fleet-42") == 42);
  REQUIRE(RobotRoster::parse("s:1", roster).empty());
  CHECK(roster.names() == std::vector<std::string>{"s-0"});
  REQUIRE(RobotRoster::parse("s:11", roster).empty());
  CHECK(roster.name(10) == "s-10");
  REQUIRE(RobotRoster::parse("x:256", roster).empty());
  CHECK(roster.name(255) == "x-255");
}

TEST_CASE("A bad robot list is refused with the reason and the roster is left alone", "[roster]") {
  RobotRoster roster;
  REQUIRE(RobotRoster::parse("a,b", roster).empty());
  CHECK(problem("").find("no robots") != std::string::npos);
  CHECK(problem("a,,b").find("robot 2") != std::string::npos);
  CHECK(problem("a,").find("robot 2") != std::string::npos);
  CHECK(problem("a,../etc").find("robot 2") != std::string::npos);
  CHECK(problem("a b").find("robot 1") != std::string::npos);
  CHECK(problem("a,b,a").find("'a' given twice") != std::string::npos);
  CHECK(problem(std::string(32, 'r')).find("31") != std::string::npos);
  CHECK(problem("fleet:0").find("1 to 256") != std::string::npos);
  CHECK(problem("fleet:257").find("1 to 256") != std::string::npos);
  CHECK(problem("fleet:-1").find("1 to 256") != std::string::npos);
  CHECK(problem("fleet:1x").find("1 to 256") != std::string::npos);
  CHECK(problem("fleet:").find("1 to 256") != std::string::npos);
  CHECK(problem("fleet:99999999999999999999").find("1 to 256") != std::string::npos);
  CHECK(problem(":3").find("fleet prefix") != std::string::npos);
  CHECK(problem("a/b:3").find("fleet prefix") != std::string::npos);
  CHECK(problem("a,b:3").find("fleet prefix") != std::string::npos);
  CHECK(problem(std::string(29, 'p') + ":11").find("longer than 31") != std::string::npos);
  CHECK(problem(std::string(29, 'p') + ":10").empty());
  std::string many;
  for (int i = 0; i < 257; ++i) many += (i ? ",r" : "r") + std::to_string(i);
  CHECK(problem(many).find("more than 256") != std::string::npos);
  CHECK(problem(std::string(20000, 'a')).find("longer than 16384") != std::string::npos);
  CHECK(roster.size() == 2);
}

TEST_CASE("The fleet of one is a robot name or nothing", "[roster]") {
  CHECK(RobotRoster::of_one("robot").partitions() == "robot");
  CHECK(RobotRoster::of_one("robot").label() == "robot");
  CHECK_THROWS_AS(RobotRoster::of_one("a,b"), std::invalid_argument);
}
