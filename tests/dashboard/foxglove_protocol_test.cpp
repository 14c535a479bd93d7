// SPDX-License-Identifier: Apache-2.0
#include "hk/dashboard/foxglove_protocol.hpp"

#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

using hk::dashboard::FoxgloveChannel;
using hk::dashboard::FoxgloveRequest;
using hk::dashboard::parse_foxglove_request;

TEST_CASE("AFoxgloveSubscribeIsParsedIntoSubscriptionAndChannelIds", "[dashboard][foxglove]") {
  FoxgloveRequest r;
  REQUIRE(
      parse_foxglove_request(
          R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":4294967295,"channelId":5}]})",
          16, &r)
          .empty());
  CHECK(r.op == FoxgloveRequest::Op::kSubscribe);
  REQUIRE(r.subscribe.size() == 2);
  CHECK(r.subscribe[0] == std::make_pair(0u, 3u));
  CHECK(r.subscribe[1] == std::make_pair(4294967295u, 5u));
  REQUIRE(
      parse_foxglove_request(R"({"op":"unsubscribe","subscriptionIds":[7, 0]})", 16, &r).empty());
  CHECK(r.op == FoxgloveRequest::Op::kUnsubscribe);
  CHECK(r.unsubscribe == std::vector<std::uint32_t>{7, 0});
}

TEST_CASE("AFoxgloveRequestThatIsNotASubscriptionIsRefusedWithoutEchoingIt",
          "[dashboard][foxglove]") {
  FoxgloveRequest r;
  for (const char* bad :
       {"",
        "{",
        "[]",
        "42",
        R"({"subscriptions":[]})",
        R"({"op":7})",
        R"({"op":"rm -rf /"})",
        R"({"op":"subscribe"})",
        R"({"op":"subscribe","subscriptions":{}})",
        R"({"op":"subscribe","subscriptions":[1]})",
        R"({"op":"subscribe","subscriptions":[{"id":1}]})",
        R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
        R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})",
        R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})",
        R"({"op":"subscribe","subscriptions":[{"id":"1","channelId":1}]})",
        R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1},{"id":1,"channelId":2}]})",
        R"({"op":"unsubscribe","subscriptionIds":[-3]})",
        R"({"op":"unsubscribe"})",
        R"({"op":"setParameters","parameters":[]})",
        R"({"op":"advertise","channels":[]})"}) {
    INFO(bad);
    const std::string problem = parse_foxglove_request(bad, 16, &r);
    CHECK_FALSE(problem.empty());
    CHECK(problem.find("rm -rf") == std::string::npos);
  }
  CHECK(parse_foxglove_request(R"({"op":"setParameters"})", 16, &r).find("capability") !=
        std::string::npos);
  std::string many = R"({"op":"unsubscribe","subscriptionIds":[)";
  for (int i = 0; i < 17; ++i) many += (i ? "," : "") + std::to_string(i);
  CHECK_FALSE(parse_foxglove_request(many + "]}", 16, &r).empty());
}

TEST_CASE("TheServersFoxgloveMessagesFollowTheSpec", "[dashboard][foxglove]") {
  const auto info = nlohmann::json::parse(hk::dashboard::foxglove_server_info("hk-monitor", "12"));
  CHECK(info["op"] == "serverInfo");
  CHECK(info["capabilities"].empty());  // read-only: no clientPublish, parameters, services
  CHECK(info["sessionId"] == "12");
  FoxgloveChannel c;
  c.id = 3;
  c.topic = "/S/hk/sensors";
  c.encoding = "cdr";
  c.schema_name = "hk::SensorFrame";
  c.schema_encoding = "omgidl";
  c.schema = "module hk { struct SensorFrame { double x; }; };";
  const auto adv = nlohmann::json::parse(hk::dashboard::foxglove_advertise({c}));
  CHECK(adv["op"] == "advertise");
  CHECK(adv["channels"][0]["id"] == 3);
  CHECK(adv["channels"][0]["schemaName"] == "hk::SensorFrame");
  CHECK(adv["channels"][0]["schemaEncoding"] == "omgidl");
  CHECK(adv["channels"][0]["schema"] == c.schema);
  const auto status = nlohmann::json::parse(hk::dashboard::foxglove_status(2, "bad \xff byte"));
  CHECK(status["level"] == 2);

  std::string frame;
  hk::dashboard::foxglove_message_data(0x04030201u, 0x0c0b0a0908070605ull, "CDR", &frame);
  const std::string expected =
      std::string("\x01\x01\x02\x03\x04\x05\x06\x07\x08\x09\x0a\x0b\x0c", 13) + "CDR";
  CHECK(frame == expected);
}
