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
    parse_config_text(text, "c.toml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST_CASE("config files are name = value lines", "[config_file]") {
  const auto e = parse_config_text(
      "# a comment\n; another\n\neps-c = 0.05\nreg=1e-3\r\nname = \"rob-1\"\nfresh = true\n"
      "max_abs_sensor = 100\nprofile = /etc/hk/p.xml\n",
      "c.toml");
  REQUIRE(e.size() == 6);
  CHECK(e[0].name == "eps-c");
  CHECK(e[0].value == "0.05");
  CHECK(e[0].line == 4);
  CHECK(e[2].value == "rob-1");
  CHECK(e[4].name == "max-abs-sensor");
  CHECK(e[5].value == "/etc/hk/p.xml");
}

// tests/fuzz/corpus/config/ keeps the input on which CLI11's own reader crashed (SEGV).
TEST_CASE("anything else in a config file is refused with the line", "[config_file][hostile]") {
  CHECK(refused("rate =[ 0\n") ==
        "c.toml line 1: a value is a word of A-Z a-z 0-9 _ . + - / : or \"quoted\" ('rate =[ 0')");
  CHECK(refused("a = 1\n[section]\n") == "c.toml line 2: expected name = value ('[section]')");
  CHECK(refused("name = \"a\\\"b\"\n") ==
        "c.toml line 1: a quoted value without quotes, backslashes or control characters "
        "('name = \"a\\x5c\"b\"')");
  CHECK(refused("name = \"open\n") ==
        "c.toml line 1: an unterminated quoted value ('name = \"open')");
  CHECK(refused("Eps = 1\n") ==
        "c.toml line 1: a flag name is lower-case letters, digits and - ('Eps = 1')");
  CHECK(refused("x =\n") == "c.toml line 1: a value after '=' ('x =')");
  CHECK(refused("x = $(id)\n").find("a value is a word") != std::string::npos);
  CHECK(refused(std::string(70000, '#')).find("larger than 65536 bytes") != std::string::npos);
  std::string many;
  for (int i = 0; i < 300; ++i) many += "a = 1\n";
  CHECK(refused(many) == "c.toml line 257: more than 256 flags ('a = 1')");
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
  const ConfigFile file("eps-c = 0.1\nconfig = /etc/shadow\n");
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
