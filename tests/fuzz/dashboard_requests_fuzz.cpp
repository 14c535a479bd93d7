// SPDX-License-Identifier: Apache-2.0
// libFuzzer: what a hostile peer can hand the dashboard (dashboard/): a request's bytes through
// websocketpp's HTTP request parser (what the server runs on every connection), its Host and
// Origin through the checks that guard the page and the stream, the --http flag's text through
// parse_listen_address, the page's commands through parse_dashboard_command, and a daemon's note
// (free text from the wire) through a live frame, whose JSON must always parse. Nothing may crash;
// a parsed address is always a valid one.
#define ASIO_STANDALONE
#include <arpa/inet.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>
#include <websocketpp/http/request.hpp>

#include "hk/dashboard/dashboard_command.hpp"
#include "hk/dashboard/listen_address.hpp"
#include "hk/dashboard/live_robot.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const hk::dashboard::ListenAddress listen{"127.0.0.1", 8080};
  try {
    websocketpp::http::parser::request request;
    request.consume(text.data(), text.size());
    if (request.ready()) {
      (void)hk::dashboard::host_allowed(request.get_header("Host"), listen);
      (void)hk::dashboard::origin_allowed(request.get_header("Origin"), listen);
    }
  } catch (const websocketpp::http::exception&) {
  }
  (void)hk::dashboard::host_allowed(text, listen);
  (void)hk::dashboard::origin_allowed(text, listen);

  hk::dashboard::ListenAddress parsed;
  if (hk::dashboard::parse_listen_address(text, &parsed).empty()) {
    in_addr a{};
    if (parsed.port < 0 || parsed.port > 65535 ||
        ::inet_pton(AF_INET, parsed.host.c_str(), &a) != 1) {
      std::abort();
    }
  }

  hk::dashboard::DashboardCommand command;
  if (hk::dashboard::parse_dashboard_command(text, &command).empty() &&
      (command.robot.empty() || !std::isfinite(command.value))) {
    std::abort();
  }

  hk::dashboard::LiveRobot robot("S", 1, 1, 2);
  hk::dashboard::DaemonHealthView health;
  health.note = text;
  robot.health("plant", health);
  const nlohmann::json frame = nlohmann::json::parse(robot.frame_json());
  if (!text.empty() && frame["health"]["plant"]["note"].get<std::string>().empty()) std::abort();
  return 0;
}
