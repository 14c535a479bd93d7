// SPDX-License-Identifier: Apache-2.0
// libFuzzer: what a hostile Foxglove client can hand hk-monitor's server: its messages through
// parse_foxglove_request (a parsed request never has more entries than asked, nor a subscription
// id twice), an --http-origin flag's text through origin_problem (an accepted origin has no path,
// no space and no quote), and any text into a status message, whose JSON must always parse.
#include <cstdint>
#include <cstdlib>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "hk/dashboard/foxglove_protocol.hpp"
#include "hk/dashboard/listen_address.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  hk::dashboard::FoxgloveRequest request;
  if (hk::dashboard::parse_foxglove_request(text, 8, &request).empty()) {
    std::set<std::uint32_t> ids;
    for (const auto& [sub, channel] : request.subscribe) {
      if (!ids.insert(sub).second) std::abort();
    }
    if (request.subscribe.size() > 8 || request.unsubscribe.size() > 8) std::abort();
  }
  if (hk::dashboard::origin_problem(text).empty() &&
      text.substr(text.find("//") + 2).find_first_of("/ \"'<>\\?#@") != std::string::npos) {
    std::abort();
  }
  const auto status =
      nlohmann::json::parse(hk::dashboard::foxglove_status(2, text), nullptr, false);
  if (status.is_discarded()) std::abort();
  return 0;
}
