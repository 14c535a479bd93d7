// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hk/node/parameter_commands.hpp"

using hk::node::make_set;
using hk::node::read_schedule;

TEST_CASE("ASetRequestCarriesOneValueOrAMatrix", "[parameter_commands]") {
  hk::ParameterUpdate u;
  CHECK(make_set("rob", "eps_c", "0.05", -1, 9, u).empty());
  CHECK(u.value() == 0.05);
  CHECK(u.request_id() == 9);
  CHECK(u.action() == hk::PARAM_SET);
  CHECK(make_set("rob", "C", "1,0,0,1", 200, 10, u).empty());
  CHECK(u.values() == std::vector<double>{1, 0, 0, 1});
  CHECK(u.apply_at_step() == 200);
  CHECK(make_set("rob", "eps_c", "1,2", -1, 11, u) == "'eps_c' takes one value");
  CHECK(make_set("rob", "eps_c", "fast", -1, 12, u) ==
        "'fast' is not a number (or a comma-separated list)");
  CHECK_FALSE(make_set("rob", "h", "1,,2", -1, 13, u).empty());
  CHECK(hk::node::wire_name("learn-controller") == "learn_controller");
}

TEST_CASE("AScheduleIsOneRequestALineWithItsStep", "[parameter_commands]") {
  std::istringstream in(
      "# Experiment I\n"
      "@0 C 0.6,0,0,0.6   # fixed\n"
      "\n"
      "@4550 learn-controller 1\n"
      "noise 0.05\n");
  std::vector<hk::ParameterUpdate> out;
  REQUIRE(read_schedule(in, "plan", "rob", 100, out).empty());
  REQUIRE(out.size() == 3);
  CHECK(out[0].name() == "C");
  CHECK(out[0].apply_at_step() == 0);
  CHECK(out[1].name() == "learn_controller");
  CHECK(out[1].apply_at_step() == 4550);
  CHECK(out[1].request_id() == 101);
  CHECK(out[2].apply_at_step() == -1);
}

TEST_CASE("AScheduleErrorNamesItsLine", "[parameter_commands]") {
  std::vector<hk::ParameterUpdate> out;
  std::istringstream bad_step("eps_c 0.1\n@x eps_c 0.2\n");
  CHECK(read_schedule(bad_step, "plan", "rob", 1, out) == "plan:2: '@x' is not @STEP");
  out.clear();
  std::istringstream extra("eps_c 0.1 0.2\n");
  CHECK(read_schedule(extra, "plan", "rob", 1, out) == "plan:1: expected [@STEP] NAME VALUE");
  out.clear();
  std::istringstream empty("# nothing\n\n");
  CHECK(read_schedule(empty, "plan", "rob", 1, out) == "plan: no request in the file");
}

TEST_CASE("AScheduleFileIsReadAsLinesOrAsAScenariosToml", "[parameter_commands]") {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("hk-schedule-" + std::to_string(static_cast<long>(::getpid())));
  std::filesystem::create_directories(dir);
  const std::string lines = (dir / "plan.txt").string(), toml = (dir / "plan.toml").string();
  std::ofstream(lines) << "eps_c 0.05\n@200 damping 0.01\n";
  std::ofstream(toml) << "[[schedule]]\nstep = 100\nname = \"eps_c\"\nvalue = 0.02\n";
  std::vector<hk::ParameterUpdate> out;
  CHECK(hk::node::read_schedule_file(lines, "rob", 1, out).empty());
  REQUIRE(out.size() == 2);
  CHECK(out[1].apply_at_step() == 200);
  out.clear();
  CHECK(hk::node::read_schedule_file(toml, "rob", 1, out).empty());
  REQUIRE(out.size() == 1);
  CHECK(out[0].apply_at_step() == 100);
  CHECK(out[0].value() == 0.02);
  // A file over the bound, and one that is not there: an error, nothing thrown.
  std::ofstream(lines) << std::string(70000, '#') << "\n";
  out.clear();
  CHECK_FALSE(hk::node::read_schedule_file(lines, "rob", 1, out).empty());
  CHECK_FALSE(hk::node::read_schedule_file((dir / "none").string(), "rob", 1, out).empty());
  std::filesystem::remove_all(dir);
}
