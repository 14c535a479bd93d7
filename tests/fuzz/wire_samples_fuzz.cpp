// SPDX-License-Identifier: Apache-2.0
// libFuzzer: raw CDR bytes from the wire into what the daemons do with them. The first byte picks
// the type; the rest is the serialized payload (CDR encapsulation header included), decoded by
// the generated PubSubType exactly as a DataReader does. Then:
//   SensorFrame      -> the controller's frame check, and a step when it passes
//   MotorFrame       -> the plant's motor check, and set_motors when it passes
//   ParameterUpdate  -> the controller's parameter requests (submit at a step and hold)
//   ControllerState  -> the monitor's checks and its det A / singular-value analysis
// The sanitizers and the asserts here must never fire.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "hk/controller/homeokinetic_controller.hpp"
#include "hk/controller/parameter_requests.hpp"
#include "hk/controller/sensor_frame_check.hpp"
#include "hk/monitor/robot_analysis.hpp"
#include "hk/node/parameter_wire.hpp"
#include "hk/plant/plant.hpp"
#include "loopPubSubTypes.h"
#include "paramsPubSubTypes.h"
#include "statePubSubTypes.h"

namespace {

template <typename PubSubType, typename T>
bool decode(const std::uint8_t* data, std::size_t size, T& sample) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  try {
    return type.deserialize(&payload, &sample);
  } catch (...) {
    return false;
  }
}

void sensor_frame(const std::uint8_t* data, std::size_t size) {
  hk::SensorFrame f;
  if (!decode<hk::SensorFramePubSubType>(data, size, f)) return;
  static hk::controller::HomeokineticController controller(3, 2);
  hk::controller::SensorFrameLimits limits{3, 2, 1e6, 128, 128};
  char reason[160];
  if (!hk::controller::check_sensor_frame(f.x().data(), f.x().size(), f.motor_count(), limits,
                                          reason, sizeof reason)) {
    return;
  }
  Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(f.x().data(), 3), y(2);
  controller.step(x, y);
  if (!y.allFinite() || !controller.state().C.allFinite()) std::abort();
}

void motor_frame(const std::uint8_t* data, std::size_t size) {
  hk::MotorFrame f;
  if (!decode<hk::MotorFramePubSubType>(data, size, f)) return;
  char reason[160];
  if (!hk::plant::check_motors(f.y().data(), f.y().size(), 3, reason, sizeof reason)) return;
  static hk::plant::Plant plant(hk::plant::PlantConfig{});
  if (static_cast<int>(f.y().size()) != plant.motors()) return;
  if (plant.set_motors(f.y().data(), f.y().size()) != hk::plant::MotorStatus::kApplied)
    std::abort();
}

void parameter_update(const std::uint8_t* data, std::size_t size) {
  hk::ParameterUpdate u;
  if (!decode<hk::ParameterUpdatePubSubType>(data, size, u)) return;
  const hk::controller::ParameterRequest r = hk::node::request_from_wire(u);
  static hk::controller::HomeokineticController controller(3, 2);
  static hk::controller::ParameterRequests requests;
  std::vector<hk::controller::RequestStatus> statuses;
  requests.handle(nullptr, r, statuses);  // before the first frame: held
  requests.handle(&controller, r, statuses);
  if (requests.pending() > hk::controller::ParameterRequests::kMaxPending) std::abort();
  requests.apply_due(controller, statuses);
  requests.release_held(controller, statuses);  // the first frame: every held one goes
  if (!controller.state().C.allFinite() || !controller.state().h.allFinite()) std::abort();
  if (controller.state().C.cwiseAbs().maxCoeff() > 100 + 1e-9 && requests.pending() == 0) {
    // C may only reach this by learning, never by a request (no step runs here).
    std::abort();
  }
}

void controller_state(const std::uint8_t* data, std::size_t size) {
  hk::ControllerState s;
  if (!decode<hk::ControllerStatePubSubType>(data, size, s)) return;
  const int n = s.sensors(), m = s.motors();
  if (n < 1 || m < 1 || n > 128 || m > 128) return;
  if (s.A().size() != static_cast<std::size_t>(n) * m) return;
  hk::monitor::RobotAnalysis analysis(n, m, hk::monitor::AnalysisSettings{});
  if (!analysis.add_model(s.A().data(), n, m)) return;
  // det A may overflow for large entries (corpus: crash-det-overflow-*), but the singular values
  // of a matrix with entries of at most 1e6 are finite.
  bool bounded = true;
  for (double a : s.A()) bounded = bounded && std::abs(a) <= 1e6;
  if (bounded) {
    for (double sv : analysis.model().singular_values) {
      if (!std::isfinite(sv)) std::abort();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || size > 300000) return 0;
  switch (data[0] % 4) {
    case 0:
      sensor_frame(data + 1, size - 1);
      break;
    case 1:
      motor_frame(data + 1, size - 1);
      break;
    case 2:
      parameter_update(data + 1, size - 1);
      break;
    default:
      controller_state(data + 1, size - 1);
      break;
  }
  return 0;
}
