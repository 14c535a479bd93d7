// SPDX-License-Identifier: Apache-2.0
#include "hk/common/config_file.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

using hk::common::parse_config_text;

namespace {

std::string refused(const std::string& text) {
  try {
    parse_config_text(text, "c.toml", "controller");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST_CASE("a config file is TOML: top-level keys and the daemon's own table", "[config_file]") {
  const std::string text =
      "# a comment\n"
      "eps-c = 0.05\n"
      "reg=1e-3\r\n"
      "name = \"rob-1\"\n"
      "fresh = true\n"
      "max_abs_sensor = 100\n"
      "profile = \"/etc/hk/p.xml\"\n"
      "[plant]\n"
      "robot = \"wheeled\"\n"
      "[controller]\n"
      "learn-controller = 0\n"
      "eps-a = 0.1\n"
      "[experiment]\n"
      "frames = 8000\n"
      "[[schedule]]\n"
      "step = 4550\n"
      "name = \"learn_controller\"\n"
      "value = 1\n";
  const auto e = parse_config_text(text, "c.toml", "controller");
  REQUIRE(e.size() == 8);
  CHECK(e[0].name == "eps-c");
  CHECK(e[0].value == "0.05");  // the shortest text that reads back as the same double
  CHECK(e[0].line == 2);
  CHECK(e[2].value == "rob-1");
  CHECK(e[3].value == "true");
  CHECK(e[4].name == "max-abs-sensor");
  CHECK(e[4].value == "100");
  CHECK(e[5].value == "/etc/hk/p.xml");
  CHECK(e[6].name == "learn-controller");
  CHECK(e[7].line == 12);
  const auto plant = parse_config_text(text, "c.toml", "plant");
  REQUIRE(plant.size() == 7);
  CHECK(plant[6].value == "wheeled");
  CHECK(hk::common::experiment_value(text, "c.toml", "frames") == "8000");
  CHECK(hk::common::experiment_value(text, "c.toml", "missing").empty());
}

TEST_CASE("a schedule is an array of tables of step, name and value", "[config_file]") {
  const auto s = hk::common::parse_schedule_text(
      "[[schedule]]\nstep = 0\nname = \"C\"\nvalue = [0.6, 0.5, 0.4, 0.3]\n"
      "[[schedule]]\nname = \"noise\"\nvalue = 0.05\n",
      "s.toml");
  REQUIRE(s.size() == 2);
  CHECK(s[0].step == 0);
  CHECK(s[0].values.size() == 4);
  CHECK(s[0].line == 1);
  CHECK(s[1].step == -1);
  CHECK(s[1].values == std::vector<double>{0.05});
}

// tests/fuzz/corpus/config/ keeps the input on which CLI11's own reader crashed (SEGV).
TEST_CASE("anything else in a config file is refused with the line", "[config_file][hostile]") {
  CHECK(refused("rate =[ 0\n").rfind("c.toml line 1: ", 0) == 0);
  CHECK(refused("a = 1\n[section]\n") ==
        "c.toml line 2: unknown table [section] (plant, controller, monitor, experiment, "
        "schedule)");
  CHECK(refused("[controller]\nrate = [1, 2]\n") ==
        "c.toml line 2: 'rate': a flag's value is a string, a number or a boolean");
  CHECK(refused("[controller]\n[controller.inner]\nx = 1\n").rfind("c.toml line 2: ", 0) == 0);
  CHECK(refused("name = \"a\\u0007b\"\n") ==
        "c.toml line 1: 'name': a string without control characters");
  CHECK(refused("name = \"open\n").rfind("c.toml line 1: ", 0) == 0);
  CHECK(refused("Eps = 1\n") ==
        "c.toml line 1: a flag name is lower-case letters, digits and - ('Eps')");
  CHECK(refused("x =\n").rfind("c.toml line 1: ", 0) == 0);
  CHECK(refused("x = $(id)\n").rfind("c.toml line 1: ", 0) == 0);
  CHECK(refused("[experiment.a.a.a]\nx = 1\n") ==
        "c.toml line 1: tables and keys are single names, not dotted paths ('[experiment.a.a.a')");
  CHECK(refused("[controller]\na.b = 1\n") ==
        "c.toml line 2: tables and keys are single names, not dotted paths ('a.b ')");
  CHECK(refused("[schedule]\nx = 1\n") ==
        "c.toml line 1: schedule is an array of tables ([[schedule]])");
  CHECK(refused("[[experiment]]\nx = 1\n") ==
        "c.toml line 1: [experiment] is one table, not an array of them");
  CHECK(refused("when = 1979-05-27\n") ==
        "c.toml line 1: 'when': a flag's value is a string, a number or a boolean");
  CHECK(refused(std::string(70000, '#')).find("larger than 65536 bytes") != std::string::npos);
  // toml++ 3.3.0 reached undefined behaviour on U+0140 (tests/fuzz/corpus/config/crash-toml-*).
  CHECK(refused("a = 1\nnoise = +1.\x01\n") ==
        "c.toml line 2: a config file is ASCII text (a byte 0x01)");
  CHECK(refused("# \xc5\x80\n") == "c.toml line 1: a config file is ASCII text (a byte 0xc5)");
  std::string many;
  for (int i = 0; i < 300; ++i) many += "a" + std::to_string(i) + " = 1\n";
  CHECK(refused(many) == "c.toml line 257: more than 256 flags");
  CHECK_THROWS_WITH(hk::common::parse_schedule_text("[[schedule]]\nstep = -2\nname = \"x\"\n"
                                                    "value = 1\n",
                                                    "s.toml"),
                    "s.toml line 2: step is a whole number >= 0");
}

TEST_CASE("the file's flags come before the command line's", "[config_file]") {
  const char* argv[] = {"hk-x", "--eps-c", "0.2"};
  CHECK(hk::common::with_config_file(3, argv) ==
        std::vector<std::string>{"hk-x", "--eps-c", "0.2"});
  const char* missing[] = {"hk-x", "--config", "/nonexistent/c.toml"};
  CHECK_THROWS_WITH(hk::common::with_config_file(3, missing), Catch::Contains("/nonexistent"));
}

namespace {

// A config file holding `text`, removed at the end of the scope.
struct ConfigFile {
  explicit ConfigFile(const std::string& text) {
    const int fd = ::mkstemp(path);
    REQUIRE(fd >= 0);
    REQUIRE(::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()));
    ::close(fd);
  }
  ~ConfigFile() { ::unlink(path); }
  char path[32] = "/tmp/hk-config-XXXXXX";
};

}  // namespace

TEST_CASE("a config file cannot name another config file", "[config_file][hostile]") {
  const ConfigFile file("eps-c = 0.1\nconfig = \"/etc/shadow\"\n");
  const char* argv[] = {"hk-x", "--config", file.path};
  CHECK_THROWS_WITH(hk::common::with_config_file(3, argv),
                    Catch::Contains("line 2: a config file cannot name another"));
}

TEST_CASE("an unknown key in a config file is refused with its line", "[config_file][hostile]") {
  const ConfigFile file("# a comment\neps-c = 0.1\neps-x = 2\n");
  const char* argv[] = {"hk-x", "--config", file.path};
  const auto known = [](const std::string& name) { return name == "eps-c" || name == "config"; };
  CHECK_THROWS_WITH(hk::common::with_config_file(3, argv, known),
                    Catch::Contains("line 3: unknown key 'eps-x'"));
}
