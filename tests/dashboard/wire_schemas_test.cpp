// SPDX-License-Identifier: Apache-2.0
#include "hk/dashboard/wire_schemas.hpp"

#include <map>
#include <stdexcept>
#include <string>

#include <catch2/catch.hpp>

using hk::dashboard::resolve_idl_includes;

TEST_CASE("IdlIncludesAreInlinedOnceInPlace", "[dashboard][foxglove]") {
  const std::map<std::string, std::string> files = {
      {"a.idl", "// a\n#include \"b.idl\"\n  #include \"c.idl\"\nmodule a {};\n"},
      {"b.idl", "#include \"c.idl\"\nconst long B = 1;\n"},
      {"c.idl", "const long C = 2;\n"},
      {"loop.idl", "#include \"loop.idl\"\nmodule l {};\n"},
      {"missing.idl", "#include \"nowhere.idl\"\n"}};
  const auto lookup = [&files](const std::string& name) {
    const auto found = files.find(name);
    return found == files.end() ? std::string() : found->second;
  };
  CHECK(resolve_idl_includes("a.idl", lookup) ==
        "// a\nconst long C = 2;\nconst long B = 1;\nmodule a {};\n");
  CHECK(resolve_idl_includes("loop.idl", lookup) == "module l {};\n");  // itself: once
  CHECK_THROWS_AS(resolve_idl_includes("missing.idl", lookup), std::invalid_argument);
}

TEST_CASE("EveryWireTopicHasItsTypeInItsResolvedIdl", "[dashboard][foxglove]") {
  const auto& topics = hk::dashboard::wire_topics();
  CHECK(topics.size() == 8);
  for (const auto& t : topics) {
    INFO(t.topic);
    const std::string schema = hk::dashboard::wire_schema(t);
    CHECK(schema.find("#include") == std::string::npos);
    CHECK(schema.find("typedef string<ROBOT_NAME_MAX> RobotName;") != std::string::npos);
    const std::string type = t.type_name.substr(t.type_name.rfind(':') + 1);
    CHECK(schema.find("struct " + type + " {") != std::string::npos);
  }
}
