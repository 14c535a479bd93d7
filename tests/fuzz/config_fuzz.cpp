// libFuzzer: the daemons' --config file reader (CLI11's TOML/INI parser, as hk-controller sets
// it up: every parameter of the table as a flag) on arbitrary text. A parse that succeeds must
// still be validated by the parameter table; nothing may crash.
#include <cstdint>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "parameter_flags.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 65536) return 0;
  CLI::App app{"config fuzz"};
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  hk::controller::ParameterFlags flags(app);
  std::string name = "robot";
  double rate = 50;
  app.add_option("--name", name);
  app.add_option("--rate", rate)->check(CLI::Range(1.0, 1000.0));
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    app.parse_from_stream(in);
    hk::controller::ControllerParams params;
    (void)flags.apply(params);
  } catch (const CLI::Error&) {
  } catch (const std::exception&) {
  }
  return 0;
}
