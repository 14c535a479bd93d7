// SPDX-License-Identifier: Apache-2.0
#include "foxglove_relay.hpp"

#include <cmath>

#include "hk/common/fixed_rate_loop.hpp"
#include "hk/dashboard/wire_schemas.hpp"

namespace hk::node {
namespace {

// wire_topics() index of each relayed channel but the scene (in Channel's order).
constexpr std::array<int, FoxgloveRelay::kChannels - 1> kWireTopic = {0, 1, 2, 4, 5, 6, 7};

}  // namespace

FoxgloveRelay::FoxgloveRelay(hk::dashboard::DashboardServer& server, std::uint32_t max_sample_bytes,
                             double max_hz)
    : server_(server),
      min_interval_ns_(max_hz > 0 ? static_cast<std::int64_t>(1e9 / max_hz) : 0),
      payload_(max_sample_bytes) {}

void FoxgloveRelay::add_robot(const std::string& robot) {
  if (channels_.count(robot) != 0) return;
  RobotChannels robot_channels;
  auto& ids = robot_channels.id;
  const auto& topics = hk::dashboard::wire_topics();
  for (int c = 0; c + 1 < kChannels; ++c) {
    const hk::dashboard::WireTopic& t = topics[kWireTopic[c]];
    hk::dashboard::FoxgloveChannel channel;
    channel.topic = "/" + robot + "/" + t.topic;
    channel.encoding = "cdr";
    channel.schema_name = t.type_name;
    channel.schema_encoding = "omgidl";
    channel.schema = hk::dashboard::wire_schema(t);
    ids[c] = server_.advertise(std::move(channel));
  }
  hk::dashboard::FoxgloveChannel scene;
  scene.topic = "/" + robot + "/scene";
  scene.encoding = "json";
  scene.schema_name = "foxglove.SceneUpdate";
  scene.schema_encoding = "jsonschema";
  scene.schema = hk::dashboard::scene_update_schema();
  ids[kScene] = server_.advertise(std::move(scene));
  channels_[robot] = robot_channels;
}

void FoxgloveRelay::scene(const std::string& robot, const hk::dashboard::ScenePose& pose) {
  const std::uint32_t id = due(robot, kScene);
  if (id == 0) return;
  for (double v : pose.position) {
    if (!std::isfinite(v)) return;
  }
  for (double v : pose.orientation) {
    if (!std::isfinite(v)) return;
  }
  server_.publish_message(id, static_cast<std::uint64_t>(hk::common::wall_clock_ns()),
                          hk::dashboard::scene_update_json(robot, pose));
}

std::uint32_t FoxgloveRelay::due(const std::string& robot, Channel channel) {
  const auto found = channels_.find(robot);
  if (found == channels_.end()) return 0;
  RobotChannels& r = found->second;
  const std::uint32_t id = r.id[channel];
  if (id == 0 || !server_.subscribed(id)) return 0;
  // Answers come in bursts (one per parameter of a list), health from three daemons at once,
  // reports once a second: only the loop's streams are thinned.
  if (channel == kParamStatus || channel == kHealth || channel == kMonitorReport) return id;
  const std::int64_t now = hk::common::monotonic_ns();
  if (r.last_sent_ns[channel] != 0 && now - r.last_sent_ns[channel] < min_interval_ns_) {
    ++thinned_;
    return 0;
  }
  r.last_sent_ns[channel] = now;
  return id;
}

void FoxgloveRelay::send(std::uint32_t id, const unsigned char* data, std::uint32_t length) {
  server_.publish_message(id, static_cast<std::uint64_t>(hk::common::wall_clock_ns()),
                          std::string(reinterpret_cast<const char*>(data), length));
}

}  // namespace hk::node
