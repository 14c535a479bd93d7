// SPDX-License-Identifier: Apache-2.0
// Writes the seed corpus of wire_samples_fuzz: one serialized sample of each type, valid and
// hostile, prefixed by the type byte the harness reads. Run: hk_fuzz_make_wire_seeds DIR
#include <cstdio>
#include <limits>
#include <string>

#include "loopPubSubTypes.h"
#include "paramsPubSubTypes.h"
#include "statePubSubTypes.h"

namespace {

template <typename PubSubType, typename T>
void write(const std::string& path, std::uint8_t kind, T& sample) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  type.serialize(&sample, &payload);
  FILE* f = std::fopen(path.c_str(), "wb");
  std::fputc(kind, f);
  std::fwrite(payload.data, 1, payload.length, f);
  std::fclose(f);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const std::string dir = argv[1];
  hk::SensorFrame s;
  s.robot("rob");
  s.wire_version(hk::WIRE_VERSION_CURRENT);
  s.motor_count(2);
  s.x({0.1, -0.2, 0.3});
  write<hk::SensorFramePubSubType>(dir + "/sensor_valid", 0, s);
  s.x({std::numeric_limits<double>::quiet_NaN(), 1e300, 0});
  write<hk::SensorFramePubSubType>(dir + "/sensor_nan", 0, s);
  hk::MotorFrame m;
  m.robot("rob");
  m.wire_version(hk::WIRE_VERSION_CURRENT);
  m.y({0.5, -0.5, 2.0});
  write<hk::MotorFramePubSubType>(dir + "/motor_valid", 1, m);
  hk::ParameterUpdate u;
  u.robot("rob");
  u.action(hk::PARAM_SET);
  u.name("C");
  u.values({1, 0, 0, 0, 1, 0});
  u.apply_at_step(5);
  write<hk::ParameterUpdatePubSubType>(dir + "/param_c_scheduled", 2, u);
  u.name("eps_c");
  u.value(0.05);
  u.values({});
  u.apply_at_step(-1);
  write<hk::ParameterUpdatePubSubType>(dir + "/param_eps_c", 2, u);
  hk::ControllerState st;
  st.robot("rob");
  st.wire_version(hk::WIRE_VERSION_CURRENT);
  st.sensors(3);
  st.motors(2);
  st.A({1, 0, 0, 1, 0.5, 0.5});
  st.C({1, 0, 0, 0, 1, 0});
  st.h({0, 0});
  st.b({0, 0, 0});
  write<hk::ControllerStatePubSubType>(dir + "/state_valid", 3, st);
  return 0;
}
