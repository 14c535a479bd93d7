// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "hk/plant/plant.hpp"

using hk::plant::MotorStatus;
using hk::plant::Plant;
using hk::plant::PlantConfig;

namespace {

struct Combination {
  hk::plant::Robot robot;
  hk::plant::SensorSet sensors;
  hk::plant::Environment environment;
};

const Combination kCombinations[] = {
    {hk::plant::Robot::kWheeled, hk::plant::SensorSet::kWheelVelocity,
     hk::plant::Environment::kFlat},
    {hk::plant::Robot::kWheeled, hk::plant::SensorSet::kWheelVelocity,
     hk::plant::Environment::kBasin},
    {hk::plant::Robot::kSphere, hk::plant::SensorSet::kAxis, hk::plant::Environment::kFlat},
    {hk::plant::Robot::kSphere, hk::plant::SensorSet::kAxis, hk::plant::Environment::kBasin},
    {hk::plant::Robot::kSphere, hk::plant::SensorSet::kInfrared, hk::plant::Environment::kFlat},
    {hk::plant::Robot::kSphere, hk::plant::SensorSet::kInfrared, hk::plant::Environment::kBasin},
    {hk::plant::Robot::kSphere, hk::plant::SensorSet::kVertical, hk::plant::Environment::kBasin},
};

PlantConfig config_of(const Combination& c, double noise, std::uint64_t seed) {
  PlantConfig config;
  config.robot = c.robot;
  config.sensors = c.sensors;
  config.environment = c.environment;
  config.sensor_noise = noise;
  config.seed = seed;
  return config;
}

// 1000 steps under a fixed, varied motor sequence; every sensor value of every step.
std::vector<double> sensor_sequence(const PlantConfig& config) {
  Plant plant(config);
  std::vector<double> y(static_cast<std::size_t>(plant.motors()));
  std::vector<double> x(static_cast<std::size_t>(plant.sensors()));
  std::vector<double> out;
  for (int t = 0; t < 1000; ++t) {
    for (std::size_t i = 0; i < y.size(); ++i) y[i] = std::sin(0.013 * t * (i + 1) + i);
    REQUIRE(plant.set_motors(y.data(), y.size()) == MotorStatus::kApplied);
    plant.step();
    plant.sense(x.data());
    out.insert(out.end(), x.begin(), x.end());
  }
  return out;
}

}  // namespace

TEST_CASE("SameSeedAndMotorsGiveBitIdenticalSensors", "[plant]") {
  for (const auto& c : kCombinations) {
    const PlantConfig config = config_of(c, 0.01, 42);
    INFO(to_string(c.robot) << "/" << to_string(c.sensors) << "/" << to_string(c.environment));
    const auto a = sensor_sequence(config);
    const auto b = sensor_sequence(config);
    CHECK(a == b);
    const auto other_seed = sensor_sequence(config_of(c, 0.01, 43));
    CHECK(a != other_seed);
    bool all_finite = true;
    for (double v : a) all_finite = all_finite && std::isfinite(v);
    CHECK(all_finite);
  }
}

TEST_CASE("BadMotorVectorsAreRejectedAndChangeNothing", "[plant]") {
  PlantConfig config;  // sphere, axis, flat
  Plant reference(config), plant(config);
  const double good[3] = {0.5, 0.0, 0.0};
  reference.set_motors(good, 3);
  plant.set_motors(good, 3);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double with_nan[3] = {0.1, nan, 0.2};
  const double with_inf[3] = {inf, 0.0, 0.0};
  const double too_many[4] = {0, 0, 0, 0};
  CHECK(plant.set_motors(with_nan, 3) == MotorStatus::kNotFinite);
  CHECK(plant.set_motors(with_inf, 3) == MotorStatus::kNotFinite);
  CHECK(plant.set_motors(too_many, 4) == MotorStatus::kWrongLength);
  CHECK(plant.set_motors(good, 2) == MotorStatus::kWrongLength);
  CHECK(hk::plant::describe(MotorStatus::kWrongLength, 4, 3) == "expected 3 motor values, got 4");
  for (int i = 0; i < 200; ++i) {
    reference.step();
    plant.step();
  }
  double a[3], b[3];
  reference.sense(a);
  plant.sense(b);
  for (int i = 0; i < 3; ++i) CHECK(a[i] == b[i]);  // the rejected vectors had no effect
}

TEST_CASE("MotorValuesAreClampedToTheUnitRange", "[plant]") {
  PlantConfig config;
  Plant clamped(config), saturated(config);
  const double big[3] = {5.0, -7.0, 0.0};
  const double unit[3] = {1.0, -1.0, 0.0};
  CHECK(clamped.set_motors(big, 3) == MotorStatus::kApplied);
  saturated.set_motors(unit, 3);
  for (int i = 0; i < 100; ++i) {
    clamped.step();
    saturated.step();
  }
  CHECK(clamped.pose().position_m == saturated.pose().position_m);
}

TEST_CASE("PlantConfigurationsAreValidated", "[plant]") {
  PlantConfig c;
  c.robot = hk::plant::Robot::kWheeled;
  c.sensors = hk::plant::SensorSet::kAxis;
  CHECK_THROWS_WITH(Plant(c), Catch::Contains("wheel velocities only"));
  c = PlantConfig{};
  c.sensors = hk::plant::SensorSet::kWheelVelocity;
  CHECK_THROWS_WITH(Plant(c), Catch::Contains("'axis', 'vertical' or 'ir'"));
  c = PlantConfig{};
  c.step_s = 0.5;
  CHECK_THROWS_WITH(Plant(c), Catch::Contains("physics step"));
  CHECK_THROWS_WITH(hk::plant::parse_robot("tank"), Catch::Contains("unknown robot 'tank'"));
  CHECK(hk::plant::parse_environment("basin") == hk::plant::Environment::kBasin);
  CHECK(hk::plant::parse_sensor_set("ir") == hk::plant::SensorSet::kInfrared);
  CHECK(hk::plant::parse_sensor_set("vertical") == hk::plant::SensorSet::kVertical);
}

TEST_CASE("PlantsInOneProcessDoNotPerturbEachOther", "[plant]") {
  const PlantConfig config = config_of(kCombinations[4], 0.0, 1);  // sphere, IR, flat
  const auto alone = sensor_sequence(config);
  // The same run, with a second plant stepped in between every step.
  Plant plant(config), other(config_of(kCombinations[3], 0.0, 2));
  std::vector<double> y(3), x(6), together;
  const double push[3] = {0.9, -0.9, 0.3};
  other.set_motors(push, 3);
  for (int t = 0; t < 1000; ++t) {
    for (std::size_t i = 0; i < y.size(); ++i) y[i] = std::sin(0.013 * t * (i + 1) + i);
    plant.set_motors(y.data(), y.size());
    plant.step();
    other.step();
    plant.sense(x.data());
    together.insert(together.end(), x.begin(), x.end());
  }
  CHECK(together == alone);
}

TEST_CASE("MotorFramesFromTheWireAreCheckedBeforeTheyApply", "[plant][hostile]") {
  char reason[64];
  const double y[3] = {0.5, -2.0, 0.0};
  CHECK(hk::plant::check_motors(y, 3, 3, reason, sizeof reason));
  CHECK_FALSE(hk::plant::check_motors(y, 2, 3, reason, sizeof reason));
  CHECK(std::string(reason) == "expected 3 motor values, got 2");
  const double nan[2] = {0.0, std::nan("")};
  CHECK_FALSE(hk::plant::check_motors(nan, 2, 2, reason, sizeof reason));
  CHECK(std::string(reason) == "y[1] is not finite");
}
