// SPDX-License-Identifier: Apache-2.0
#pragma once
// The Foxglove WebSocket protocol, v1 (subprotocol "foxglove.websocket.v1"; the spec is
// github.com/foxglove/ws-protocol, docs/spec.md), the part a read-only server speaks:
//   server -> client: serverInfo, advertise, status (JSON texts) and Message Data (binary:
//                     opcode 0x01, uint32 subscription id, uint64 receive time in ns, both
//                     little-endian, then the message as its channel's encoding has it);
//   client -> server: subscribe and unsubscribe. Every other op (publishing, parameters,
//                     services) needs a capability this server does not declare: refused.
// Plain C++ (nlohmann::json), no socket: dashboard_server.cpp holds the connections.

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace hk::dashboard {

inline constexpr const char* kFoxgloveSubprotocol = "foxglove.websocket.v1";
// The same protocol under the name Foxglove's newer clients offer (taken as well).
inline constexpr const char* kFoxgloveSdkSubprotocol = "foxglove.sdk.v1";

// One advertised channel: a topic of one robot, with its schema.
struct FoxgloveChannel {
  std::uint32_t id = 0;  // 1, 2, ...: unique for the server's life
  std::string topic;
  std::string encoding;  // "cdr" or "json"
  std::string schema_name;
  std::string schema_encoding;  // "omgidl" or "jsonschema"
  std::string schema;
};

// A client's request, parsed.
struct FoxgloveRequest {
  enum class Op { kSubscribe, kUnsubscribe };
  Op op = Op::kSubscribe;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> subscribe;  // subscription id, channel id
  std::vector<std::uint32_t> unsubscribe;                          // subscription ids
};

// Empty when `text` is a subscribe or unsubscribe of at most `max_entries` entries, with every
// id an integer in [0, 2^32), and no subscription id twice (then *out holds it); otherwise what
// is wrong with it, in a line (no part of the text is echoed in it beyond a known op's name).
std::string parse_foxglove_request(const std::string& text, std::size_t max_entries,
                                   FoxgloveRequest* out);

std::string foxglove_server_info(const std::string& name, const std::string& session_id);
std::string foxglove_advertise(const std::vector<FoxgloveChannel>& channels);
// level: 0 info, 1 warning, 2 error.
std::string foxglove_status(int level, const std::string& message);

// The Message Data header (13 bytes) followed by `payload`, into *out (its capacity reused).
void foxglove_message_data(std::uint32_t subscription, std::uint64_t receive_time_ns,
                           const std::string& payload, std::string* out);

}  // namespace hk::dashboard
