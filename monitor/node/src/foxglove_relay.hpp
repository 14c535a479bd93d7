// SPDX-License-Identifier: Apache-2.0
#pragma once
// What Foxglove clients of hk-monitor see (dashboard_server.hpp speaks the protocol): per robot,
// a channel for each hk/* topic the monitor reads or writes, named /ROBOT/hk/sensors and so on,
// encoding cdr, schema the topic type's IDL (wire_schemas.hpp); and /ROBOT/scene, the body in 3D
// (foxglove_scene.hpp). A sample goes out only once the monitor has admitted it (valid name,
// partition, pinned writer, size), serialized again by the type's own PubSubType (CDR with its
// encapsulation header, as on the wire), and only while some client subscribes to it; a
// channel of the loop (sensors, motors, state, pose, scene) is thinned to at most max_hz (a 1 kHz
// robot would otherwise cost the monitor a core per subscribed client), the thinned ones counted.

#include <array>
#include <cstdint>
#include <map>
#include <string>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "hk/dashboard/dashboard_server.hpp"
#include "hk/dashboard/foxglove_scene.hpp"

namespace hk::node {

class FoxgloveRelay {
 public:
  // The channels of a robot: the wire_topics() index of each, and the scene.
  enum Channel { kSensors, kMotors, kState, kParamStatus, kPose, kHealth, kMonitorReport, kScene };
  static constexpr int kChannels = 8;

  // `max_sample_bytes`: the largest serialized sample of any relayed type (its m_typeSize);
  // max_hz > 0: at most that many messages a second per channel.
  FoxgloveRelay(hk::dashboard::DashboardServer& server, std::uint32_t max_sample_bytes,
                double max_hz);

  // Advertises the robot's channels (once; a robot beyond the server's channels gets none).
  void add_robot(const std::string& robot);

  // `sample` of `robot` on `channel`, if a client subscribes: serialized with `type`.
  template <class PubSubType, class Sample>
  void relay(const std::string& robot, Channel channel, PubSubType& type, Sample& sample) {
    const std::uint32_t id = due(robot, channel);
    if (id == 0) return;
    payload_.length = 0;
    payload_.pos = 0;
    if (!type.serialize(&sample, &payload_)) {
      ++not_serialized_;
      return;
    }
    send(id, payload_.data, payload_.length);
  }

  // The robot's body at `pose`, if a client subscribes to its scene. Non-finite poses are not
  // drawn.
  void scene(const std::string& robot, const hk::dashboard::ScenePose& pose);

  std::uint64_t thinned() const { return thinned_; }
  std::uint64_t not_serialized() const { return not_serialized_; }

 private:
  struct RobotChannels {
    std::array<std::uint32_t, kChannels> id{};
    std::array<std::int64_t, kChannels> last_sent_ns{};
  };
  // The channel's id when a client subscribes to it and its next message is due (then it is
  // taken as sent), else 0.
  std::uint32_t due(const std::string& robot, Channel channel);
  void send(std::uint32_t id, const unsigned char* data, std::uint32_t length);

  hk::dashboard::DashboardServer& server_;
  std::int64_t min_interval_ns_;
  std::uint64_t thinned_ = 0, not_serialized_ = 0;
  std::map<std::string, RobotChannels> channels_;
  eprosima::fastrtps::rtps::SerializedPayload_t payload_;  // reused: sized once
};

}  // namespace hk::node
