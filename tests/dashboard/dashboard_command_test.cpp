// SPDX-License-Identifier: Apache-2.0
#include "hk/dashboard/dashboard_command.hpp"

#include <string>

#include <catch2/catch.hpp>

using hk::dashboard::DashboardCommand;
using hk::dashboard::parse_dashboard_command;

TEST_CASE("ThePagesCommandsAreASetOrAListOfAValidRobot", "[dashboard]") {
  DashboardCommand c;
  REQUIRE(parse_dashboard_command(R"({"type":"set","robot":"S","name":"eps_c","value":0.05})", &c)
              .empty());
  CHECK(c.type == DashboardCommand::Type::kSet);
  CHECK(c.robot == "S");
  CHECK(c.name == "eps_c");
  CHECK(c.value == 0.05);
  REQUIRE(parse_dashboard_command(R"({"type":"list","robot":"rob-2"})", &c).empty());
  CHECK(c.type == DashboardCommand::Type::kList);
  CHECK(c.robot == "rob-2");
}

TEST_CASE("AnyOtherMessageFromThePageIsRefusedWithItsReason", "[dashboard]") {
  for (const char* bad : {
           "",
           "null",
           "[1]",
           "{",
           R"({"type":"set"})",
           R"({"type":"drop","robot":"S"})",
           R"({"type":"set","robot":"../etc","name":"eps_c","value":1})",
           R"({"type":"set","robot":"S","name":"eps c; rm -rf","value":1})",
           R"({"type":"set","robot":"S","name":"EPS_C","value":1})",
           R"({"type":"set","robot":"S","name":"","value":1})",
           R"({"type":"set","robot":"S","name":"eps_c","value":"0.1"})",
           R"({"type":"set","robot":"S","name":"eps_c","value":1e999})",
           R"({"type":"set","robot":"S","name":"eps_c"})",
           R"({"type":1,"robot":"S"})",
       }) {
    DashboardCommand untouched;
    untouched.name = "kept";
    INFO(bad);
    CHECK_FALSE(parse_dashboard_command(bad, &untouched).empty());
    CHECK(untouched.name == "kept");
  }
}
