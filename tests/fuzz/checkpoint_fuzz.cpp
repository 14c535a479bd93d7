// SPDX-License-Identifier: Apache-2.0
// libFuzzer: the checkpoint loader (depth-limited JSON, then the checkpoint's fields) on arbitrary
// bytes. A checkpoint it accepts must give a controller within the wire bounds that can step.
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "hk/controller/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > hk::controller::kMaxCheckpointBytes) return 0;
  try {
    const auto json = hk::controller::parse_checkpoint_text(
        std::string(reinterpret_cast<const char*>(data), size));
    auto controller = hk::controller::controller_from_checkpoint(json);
    if (controller.sensors() < 1 || controller.sensors() > 128 || controller.motors() < 1 ||
        controller.motors() > 128) {
      std::abort();
    }
    Eigen::VectorXd x = Eigen::VectorXd::Constant(controller.sensors(), 0.1),
                    y(controller.motors());
    controller.step(x, y);
    if (!y.allFinite()) std::abort();
  } catch (const std::runtime_error&) {
  }
  return 0;
}
