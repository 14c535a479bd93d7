// SPDX-License-Identifier: Apache-2.0
// hk-replay: runs the reference homeokinetic step (docs/design.md) over a recorded sensor log.
//
//   hk-replay --motors M [parameter flags] [--state-out FILE] < sensors.csv > motors.csv
//
// Output: "step,y0,...,y{m-1},E", then one row per input row, 17 significant digits. Rows are
// written whole; on bad input the rows before it stay written, the message names the line, and
// the exit status is 1.

#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "hk/common/command_line.hpp"
#include "hk/common/finite_validators.hpp"

#include "bounds.h"
#include "hk/common/atomic_file.hpp"
#include "hk/controller/checkpoint.hpp"
#include "hk/controller/homeokinetic_controller.hpp"
#include "hk/controller/motor_log.hpp"
#include "hk/controller/parameter_table.hpp"
#include "hk/controller/sensor_log.hpp"
#include "parameter_flags.hpp"

namespace {

using hk::controller::ControllerParams;
using hk::controller::HomeokineticController;

constexpr int kExitBadInput = 1;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "hk-replay: replay a recorded sensor log through the homeokinetic controller "
      "(Der, Hesse, Martius 2006) and print the motor values and the time-loop error E per "
      "step.\nInput (stdin): one row per step of n comma-separated sensor values; lines "
      "starting with '#' and blank lines are skipped.\nOutput (stdout): step,y0,...,y{m-1},E "
      "with 17 significant digits (E = 0 at step 0).",
      "hk-replay"};
  hk::common::add_version_flag(app, hk::WIRE_VERSION_CURRENT);
  int motors = 0;
  std::string state_out;
  app.add_option("--motors", motors, "number of motor values m")
      ->required()
      ->check(hk::common::FiniteRange(1, static_cast<int>(hk::MOTORS_MAX)));
  const hk::controller::ParameterFlags parameter_flags(app);
  app.add_option("--state-out", state_out,
                 "write the final C, h, A, b as JSON to this file (atomically)");
  if (const int status = hk::common::parse_flags(app, argc, argv); status >= 0) return status;

  ControllerParams params;
  if (const std::string error = parameter_flags.apply(params); !error.empty()) {
    std::cerr << "hk-replay: " << error << "\n";
    return 2;
  }

  hk::controller::SensorLogReader reader(std::cin, static_cast<int>(hk::SENSORS_MAX));
  Eigen::VectorXd x;
  try {
    if (!reader.next(x)) {
      std::cerr << "hk-replay: the input has no sensor rows (" << reader.line() << " lines read)\n";
      return kExitBadInput;
    }
  } catch (const hk::controller::SensorLogError& e) {
    std::cerr << "hk-replay: " << e.what() << "\n";
    return kExitBadInput;
  }

  HomeokineticController controller(reader.columns(), motors, params);
  Eigen::VectorXd y(motors);
  bool warned_singular = false;
  hk::controller::write_motor_log_header(stdout, motors);
  try {
    do {
      if (controller.step(x, y) != hk::controller::StepStatus::kOk) {
        std::cerr << "hk-replay: line " << reader.line() << ": the controller rejected the row\n";
        return kExitBadInput;
      }
      const auto& report = controller.last_report();
      if (report.singular && !warned_singular) {
        std::cerr << "hk-replay: line " << reader.line() << " (step " << controller.state().step - 1
                  << "): L L^T is singular, C and h were not updated (E = inf); "
                  << (controller.params().reg > 0 ? "a larger --reg may help"
                                                  : "use --reg > 0 when there are more sensors "
                                                    "than motors")
                  << "\n";
        warned_singular = true;
      }
      hk::controller::write_motor_log_row(stdout, controller.state().step - 1, y.data(),
                                          static_cast<int>(y.size()), report.E);
    } while (reader.next(x));
  } catch (const hk::controller::SensorLogError& e) {
    std::fflush(stdout);
    std::cerr << "hk-replay: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (std::fflush(stdout) != 0) {
    std::perror("hk-replay: cannot write the output");
    return kExitBadInput;
  }
  if (!state_out.empty()) {
    try {
      hk::common::write_file_atomically(
          state_out, hk::controller::learnt_matrices_json(controller.state()).dump() + "\n");
    } catch (const std::exception& e) {
      std::cerr << "hk-replay: " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  return 0;
}
