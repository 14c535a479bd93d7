// SPDX-License-Identifier: Apache-2.0
#include "hk/node/controller_flags.hpp"

#include "bounds.h"
#include "hk/common/finite_validators.hpp"

namespace hk::node {

void add_controller_flags(CLI::App& app, ControllerNodeConfig& c) {
  app.add_option("--rate", c.rate_hz, "realtime: control rate in Hz")
      ->check(hk::common::FiniteRange(0.1, 1000.0))
      ->capture_default_str();
  app.add_option("--sensors", c.sensors, "n (0: from the first sensor frame)")
      ->check(hk::common::FiniteRange(0, static_cast<int>(hk::SENSORS_MAX)));
  app.add_option("--motors", c.motors, "m (0: the plant's motor count in the first frame)")
      ->check(hk::common::FiniteRange(0, static_cast<int>(hk::MOTORS_MAX)));
  app.add_option("--checkpoint", c.checkpoint,
                 "checkpoint file (JSON): resumed from at start unless --fresh, written every "
                 "--checkpoint-every steps and at exit");
  app.add_option("--checkpoint-dir", c.checkpoint_dir,
                 "with --robots: each robot's checkpoint is DIR/NAME.json (as --checkpoint)");
  app.add_option("--checkpoint-every", c.checkpoint_every,
                 "steps between checkpoints (0: only at exit)")
      ->capture_default_str();
  app.add_flag("--fresh", c.fresh, "ignore an existing checkpoint and start from the parameters");
  app.add_option("--state-every", c.state_every,
                 "publish hk/state every this many steps (0: never)")
      ->capture_default_str();
  app.add_option("--sensor-deadline", c.sensor_deadline_s,
                 "seconds without a sensor frame before learning freezes (0: five periods in "
                 "realtime, 1 s in lockstep)")
      ->check(hk::common::FiniteRange(0.0, 3600.0));
  app.add_option("--max-abs-sensor", c.max_abs_sensor, "frames with a larger |x| are rejected")
      ->check(hk::common::FinitePositive())
      ->capture_default_str();
  app.add_option("--steps", c.steps,
                 "stop after answering this many new frames (0: run until a signal)")
      ->capture_default_str();
  app.add_option("--idle-exit", c.idle_exit_s,
                 "exit after this many seconds without a sensor frame (0: never)")
      ->check(hk::common::FiniteRange(0.0, 86400.0));
  app.add_option("--record-sensors", c.record_sensors,
                 "write every learnt-from sensor vector as CSV (hk-replay's input format)");
  app.add_option("--record-motors", c.record_motors,
                 "write step,y0..,E per step as CSV (hk-replay's output format)");
}

}  // namespace hk::node
