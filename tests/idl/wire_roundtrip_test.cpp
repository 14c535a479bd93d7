// SPDX-License-Identifier: Apache-2.0
// Every topic type of the wire contract survives CDR serialization with its values intact, at
// its bounds too, and its key is the robot name.
#include <catch2/catch.hpp>

#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "loopPubSubTypes.h"
#include "observationPubSubTypes.h"
#include "paramsPubSubTypes.h"
#include "statePubSubTypes.h"

namespace {

template <typename PubSubType, typename Message>
Message round_trip(const Message& sent) {
  PubSubType type;
  Message copy = sent;
  const uint32_t size = type.getSerializedSizeProvider(&copy)();
  REQUIRE(size <= type.m_typeSize);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(size);
  REQUIRE(type.serialize(&copy, &payload));
  Message received;
  REQUIRE(type.deserialize(&payload, &received));
  return received;
}

template <typename PubSubType, typename Message>
eprosima::fastrtps::rtps::InstanceHandle_t key_of(Message message) {
  PubSubType type;
  REQUIRE(type.m_isGetKeyDefined);
  eprosima::fastrtps::rtps::InstanceHandle_t handle;
  REQUIRE(type.getKey(&message, &handle));
  return handle;
}

std::vector<double> ramp(std::size_t n, double start) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = start + 0.25 * static_cast<double>(i);
  return v;
}

}  // namespace

TEST_CASE("SensorFrameSurvivesTheWire", "[wire]") {
  hk::SensorFrame f;
  f.robot("sphere-1");
  f.wire_version(hk::WIRE_VERSION_CURRENT);
  f.seq(123456789012ull);
  f.sim_time_s(12.34);
  f.stamp_ns(1700000000123456789ull);
  f.motor_count(3);
  f.x(ramp(hk::SENSORS_MAX, -1.0));
  const hk::SensorFrame g = round_trip<hk::SensorFramePubSubType>(f);
  CHECK(g == f);
  CHECK(g.x().size() == hk::SENSORS_MAX);
  CHECK(g.x().back() == f.x().back());

  hk::SensorFrame other = f;
  other.seq(1);
  other.x({0.5});
  CHECK(key_of<hk::SensorFramePubSubType>(f) == key_of<hk::SensorFramePubSubType>(other));
  other.robot("sphere-2");
  CHECK_FALSE(key_of<hk::SensorFramePubSubType>(f) == key_of<hk::SensorFramePubSubType>(other));
}

TEST_CASE("MotorFrameSurvivesTheWire", "[wire]") {
  hk::MotorFrame f;
  f.robot(std::string(hk::ROBOT_NAME_MAX, 'r'));
  f.wire_version(hk::WIRE_VERSION_CURRENT);
  f.seq(42);
  f.stamp_ns(7);
  f.y({-1.0, 0.0, 1.0, 0.123456789012345678});
  CHECK(round_trip<hk::MotorFramePubSubType>(f) == f);
}

TEST_CASE("ControllerStateSurvivesTheWireAtItsBounds", "[wire]") {
  hk::ControllerState s;
  s.robot("wheeled");
  s.wire_version(hk::WIRE_VERSION_CURRENT);
  s.step(4550);
  s.sensor_seq(4551);
  s.stamp_ns(99);
  s.sensors(hk::SENSORS_MAX);
  s.motors(hk::MOTORS_MAX);
  s.C(ramp(hk::MATRIX_MAX, 0.5));
  s.h(ramp(hk::MOTORS_MAX, -0.5));
  s.A(ramp(hk::MATRIX_MAX, 1.5));
  s.b(ramp(hk::SENSORS_MAX, 2.5));
  s.E(0.0123);
  s.xi_norm(0.5);
  s.learn_controller(true);
  s.learn_model(false);
  s.learning_frozen(true);
  s.rejected_frames(3);
  s.singular_steps(4);
  const hk::ControllerState r = round_trip<hk::ControllerStatePubSubType>(s);
  CHECK(r == s);
  CHECK(r.A().size() == hk::MATRIX_MAX);
}

TEST_CASE("ParameterMessagesSurviveTheWire", "[wire]") {
  hk::ParameterUpdate u;
  u.robot("wheeled");
  u.request_id(77);
  u.action(hk::PARAM_SET);
  u.name("learn_controller");
  u.value(1.0);
  u.values({0.6, 0.6, 0.6, 0.6});
  u.apply_at_step(4550);
  CHECK(round_trip<hk::ParameterUpdatePubSubType>(u) == u);

  hk::ParameterStatus st;
  st.robot("wheeled");
  st.request_id(77);
  st.name("eps_c");
  st.result(hk::PARAM_REJECTED_OUT_OF_RANGE);
  st.value(-1.0);
  st.min_value(0.0);
  st.max_value(10.0);
  st.reason("'eps_c' = -1 is outside [0, 10]");
  st.step(12);
  const hk::ParameterStatus r = round_trip<hk::ParameterStatusPubSubType>(st);
  CHECK(r == st);
  CHECK(r.result() == hk::PARAM_REJECTED_OUT_OF_RANGE);
}

TEST_CASE("ObservationMessagesSurviveTheWire", "[wire]") {
  hk::PlantPose p;
  p.robot("sphere");
  p.seq(5);
  p.sim_time_s(0.05);
  p.stamp_ns(11);
  p.position_m({1.0, -2.0, 0.5});
  p.orientation({1.0, 0.0, 0.0, 0.0});
  p.linear_velocity_m_s({0.1, 0.2, 0.3});
  p.angular_velocity_rad_s({-0.1, -0.2, -0.3});
  CHECK(round_trip<hk::PlantPosePubSubType>(p) == p);

  hk::DaemonHealth h;
  h.robot("sphere");
  h.daemon("controller");
  h.wire_version(hk::WIRE_VERSION_CURRENT);
  h.stamp_ns(12);
  h.steps(1000);
  h.rate_hz(49.9);
  h.overruns(1);
  h.deadline_misses(2);
  h.rejected_frames(3);
  h.wakeup_latency_p50_us(40.0);
  h.wakeup_latency_p99_us(120.0);
  h.wakeup_latency_max_us(400.0);
  h.learning_frozen(false);
  h.note("ok");
  CHECK(round_trip<hk::DaemonHealthPubSubType>(h) == h);
  hk::DaemonHealth plant = h;
  plant.daemon("plant");
  CHECK_FALSE(key_of<hk::DaemonHealthPubSubType>(h) == key_of<hk::DaemonHealthPubSubType>(plant));

  hk::MonitorReport m;
  m.robot("sphere");
  m.stamp_ns(13);
  m.step(2000);
  m.sim_time_s(40.0);
  m.det_A(0.25);
  m.singular_values_A({1.0, 0.5, 0.5});
  m.window_s(2.0);
  m.hop_s(0.5);
  m.dominant_frequency_hz(ramp(hk::CHANNELS_MAX, 0.0));
  m.dominant_power(ramp(hk::CHANNELS_MAX, 1.0));
  m.E(0.01);
  m.rate_hz(50.0);
  m.deadline_misses(0);
  m.rejected_frames(0);
  CHECK(round_trip<hk::MonitorReportPubSubType>(m) == m);
}
