// SPDX-License-Identifier: Apache-2.0
// Plant benchmark: physics steps per second and real-time factor, in-process, one core, for
// every robot / sensor / environment combination. Each step includes the motor command, the
// servo forces, collision, the ODE quick-step and a sensor read. Writes JSON to the path given.
//
//   hk_plant_bench OUT.json [--quick]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hk/plant/plant.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using hk::plant::Environment;
using hk::plant::Robot;
using hk::plant::SensorSet;

struct Case {
  Robot robot;
  SensorSet sensors;
  Environment environment;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help") {
    std::cerr << "usage: hk_plant_bench OUT.json [--quick]\n"
                 "Physics steps per second and real-time factor of every plant combination.\n";
    return argc < 2 ? 2 : 0;
  }
  const bool quick = argc > 2 && std::string(argv[2]) == "--quick";
  const int batches = quick ? 3 : 7;
  const int per_batch = quick ? 2000 : 20000;
  const Case cases[] = {
      {Robot::kWheeled, SensorSet::kWheelVelocity, Environment::kFlat},
      {Robot::kWheeled, SensorSet::kWheelVelocity, Environment::kBasin},
      {Robot::kSphere, SensorSet::kAxis, Environment::kFlat},
      {Robot::kSphere, SensorSet::kAxis, Environment::kBasin},
      {Robot::kSphere, SensorSet::kInfrared, Environment::kFlat},
      {Robot::kSphere, SensorSet::kInfrared, Environment::kBasin},
  };
  std::printf("%8s %6s %6s %8s %14s %10s\n", "robot", "sense", "env", "step_s", "steps/s", "rtf");
  nlohmann::json out_cases = nlohmann::json::array();
  for (const Case& c : cases) {
    hk::plant::PlantConfig config;
    config.robot = c.robot;
    config.sensors = c.sensors;
    config.environment = c.environment;
    hk::plant::Plant plant(config);
    std::vector<double> y(static_cast<std::size_t>(plant.motors()));
    std::vector<double> x(static_cast<std::size_t>(plant.sensors()));
    long t = 0;
    const auto step = [&] {
      for (std::size_t i = 0; i < y.size(); ++i) y[i] = std::sin(0.01 * t * (i + 1));
      plant.set_motors(y.data(), y.size());
      plant.step();
      plant.sense(x.data());
      ++t;
    };
    for (int i = 0; i < 500; ++i) step();  // warm-up
    std::vector<double> rates;
    for (int b = 0; b < batches; ++b) {
      const auto start = Clock::now();
      for (int i = 0; i < per_batch; ++i) step();
      rates.push_back(per_batch / std::chrono::duration<double>(Clock::now() - start).count());
    }
    std::sort(rates.begin(), rates.end());
    const double steps_per_s = rates[rates.size() / 2];
    const double rtf = steps_per_s * config.step_s;
    std::printf("%8s %6s %6s %8.3f %14.0f %10.0f\n", to_string(c.robot).c_str(),
                to_string(c.sensors).c_str(), to_string(c.environment).c_str(), config.step_s,
                steps_per_s, rtf);
    out_cases.push_back({{"robot", to_string(c.robot)},
                         {"sensors", to_string(c.sensors)},
                         {"env", to_string(c.environment)},
                         {"step_s", config.step_s},
                         {"steps_per_s", steps_per_s},
                         {"rtf", rtf}});
  }
  std::ofstream file(argv[1]);
  file << nlohmann::json{{"cases", out_cases},
                         {"note", "median of batches; one core; Release -O3 -march=native"}}
              .dump(2)
       << "\n";
  if (!file) {
    std::cerr << "cannot write " << argv[1] << "\n";
    return 1;
  }
  return 0;
}
