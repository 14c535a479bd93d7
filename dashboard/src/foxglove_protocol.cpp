// SPDX-License-Identifier: Apache-2.0
#include "hk/dashboard/foxglove_protocol.hpp"

#include <set>

#include <nlohmann/json.hpp>

namespace hk::dashboard {
namespace {

using nlohmann::json;

// A JSON number that is an integer in [0, 2^32): else false.
bool read_u32(const json& value, std::uint32_t* out) {
  if (!value.is_number_integer()) return false;
  if (value.is_number_unsigned()) {
    const auto v = value.get<std::uint64_t>();
    if (v > 0xFFFFFFFFull) return false;
    *out = static_cast<std::uint32_t>(v);
    return true;
  }
  const auto v = value.get<std::int64_t>();
  if (v < 0 || v > 0xFFFFFFFFll) return false;
  *out = static_cast<std::uint32_t>(v);
  return true;
}

std::string parse_subscribe(const json& request, std::size_t max_entries, FoxgloveRequest* out) {
  const auto found = request.find("subscriptions");
  if (found == request.end() || !found->is_array()) return "subscribe without subscriptions";
  if (found->size() > max_entries) return "too many subscriptions in one request";
  std::set<std::uint32_t> ids;
  for (const json& entry : *found) {
    if (!entry.is_object()) return "a subscription that is not an object";
    const auto id = entry.find("id");
    const auto channel = entry.find("channelId");
    std::uint32_t sub = 0, chan = 0;
    if (id == entry.end() || channel == entry.end() || !read_u32(*id, &sub) ||
        !read_u32(*channel, &chan)) {
      return "a subscription without an integer id and channelId in [0, 2^32)";
    }
    if (!ids.insert(sub).second) return "a subscription id twice in one request";
    out->subscribe.emplace_back(sub, chan);
  }
  out->op = FoxgloveRequest::Op::kSubscribe;
  return "";
}

std::string parse_unsubscribe(const json& request, std::size_t max_entries, FoxgloveRequest* out) {
  const auto found = request.find("subscriptionIds");
  if (found == request.end() || !found->is_array()) return "unsubscribe without subscriptionIds";
  if (found->size() > max_entries) return "too many subscription ids in one request";
  for (const json& entry : *found) {
    std::uint32_t sub = 0;
    if (!read_u32(entry, &sub)) return "a subscription id that is not an integer in [0, 2^32)";
    out->unsubscribe.push_back(sub);
  }
  out->op = FoxgloveRequest::Op::kUnsubscribe;
  return "";
}

}  // namespace

std::string parse_foxglove_request(const std::string& text, std::size_t max_entries,
                                   FoxgloveRequest* out) {
  *out = FoxgloveRequest{};
  const json request = json::parse(text, nullptr, false);
  if (request.is_discarded() || !request.is_object()) return "not a JSON object";
  const auto op = request.find("op");
  if (op == request.end() || !op->is_string()) return "no op";
  const std::string& name = op->get_ref<const std::string&>();
  if (name == "subscribe") return parse_subscribe(request, max_entries, out);
  if (name == "unsubscribe") return parse_unsubscribe(request, max_entries, out);
  static const std::set<std::string> known = {"advertise",
                                              "unadvertise",
                                              "getParameters",
                                              "setParameters",
                                              "subscribeParameterUpdates",
                                              "unsubscribeParameterUpdates",
                                              "callService",
                                              "subscribeConnectionGraph",
                                              "unsubscribeConnectionGraph",
                                              "fetchAsset"};
  if (known.count(name) != 0) return "op " + name + " needs a capability this server lacks";
  return "an unknown op";
}

std::string foxglove_server_info(const std::string& name, const std::string& session_id) {
  return json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", json::array()},
              {"metadata", json::object()},
              {"sessionId", session_id}}
      .dump();
}

std::string foxglove_advertise(const std::vector<FoxgloveChannel>& channels) {
  json list = json::array();
  for (const FoxgloveChannel& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schemaEncoding", c.schema_encoding},
                    {"schema", c.schema}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string foxglove_status(int level, const std::string& message) {
  return json{{"op", "status"}, {"level", level}, {"message", message}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

void foxglove_message_data(std::uint32_t subscription, std::uint64_t receive_time_ns,
                           const std::string& payload, std::string* out) {
  out->clear();
  out->push_back('\x01');
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((subscription >> (8 * i)) & 0xFF));
  for (int i = 0; i < 8; ++i) {
    out->push_back(static_cast<char>((receive_time_ns >> (8 * i)) & 0xFFu));
  }
  out->append(payload);
}

}  // namespace hk::dashboard
