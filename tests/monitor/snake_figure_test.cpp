// SPDX-License-Identifier: Apache-2.0
// The snake's figure (snake_figure.hpp): drawn from a run's records with and without a wave mode,
// its data as the script reads it, and a fixed script that runs nothing it is handed.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "hk/monitor/figure_renderer.hpp"
#include "hk/monitor/snake_figure.hpp"

using namespace hk::monitor;

namespace {

constexpr double kTwoPi = 6.283185307179586;

// 120 s at 50 Hz of 6 joints: a travelling wave (wave) or each joint on its own; a straight path.
std::string snake_run(const std::string& dir, bool wave) {
  std::filesystem::create_directories(dir);
  std::ofstream sensors(dir + "/sensors.csv"), pose(dir + "/pose.csv");
  sensors << "seq,t,x0,x1,x2,x3,x4,x5\n";
  pose << "seq,t,px,py\n";
  unsigned noise = 5;
  for (int i = 0; i < 120 * 50; ++i) {
    const double t = i * 0.02;
    sensors << i << ',' << t;
    for (int k = 0; k < 6; ++k) {
      noise = noise * 1103515245u + 12345u;
      const double u = static_cast<double>((noise >> 8) % 2001) / 1000.0 - 1.0;
      sensors << ',' << (wave ? 0.4 * std::sin(kTwoPi * t - 0.8 * k) + 0.01 * u : 0.5 * u);
    }
    sensors << '\n';
    pose << i << ',' << t << ',' << 0.01 * t << ",0\n";
  }
  return dir;
}

std::string text_of(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("TheSnakeFigureIsDrawnWithItsWaveModeOrWithout", "[monitor][figures][snake]") {
  for (bool wave : {true, false}) {
    const std::string dir = snake_run(wave ? "snake_figure_wave" : "snake_figure_noise", wave);
    const std::string pwned = std::filesystem::absolute(dir + "/PWNED").string();
    const SnakeModes modes = snake_modes(dir, 1);
    CHECK((modes.longest_wave >= 0) == wave);
    write_snake_figure_data(dir, modes);
    const std::string pca = text_of(dir + "/joint_pca.csv");
    CHECK(pca.rfind("# component,wave_mode_share,whole_run_share\n1,", 0) == 0);
    CHECK(std::count(pca.begin(), pca.end(), '\n') == 7);
    // 20 s of 6 joints at 50 Hz, each time a group and a blank line.
    const std::string zoom = text_of(dir + "/joint_zoom.csv");
    CHECK(std::count(zoom.begin(), zoom.end(), '\n') == 1 + 1000 * 7);
    const std::string image = text_of(dir + "/joint_image.csv");
    CHECK(std::count(image.begin(), image.end(), '\n') == 1 + 60 * 7);
    const std::string held = text_of(dir + "/joint_modes.csv");
    CHECK(std::count(held.begin(), held.end(), '\n') == (wave ? 2 : 1));
    // Joint k runs 0.8 rad behind joint k - 1 in the wave, locked.
    std::istringstream lags(text_of(dir + "/joint_lags.csv"));
    std::string row;
    std::getline(lags, row);
    CHECK(row == "# joint,lag_behind_previous_rad,locking_with_previous");
    int rows = 0;
    while (std::getline(lags, row)) {
      int k = -1;
      double lag = 0, locking = 0;
      REQUIRE(std::sscanf(row.c_str(), "%d,%lf,%lf", &k, &lag, &locking) == 3);
      CHECK(k == rows + 1);
      CHECK(lag == Approx(0.8).margin(0.05));
      CHECK(locking > 0.95);
      ++rows;
    }
    CHECK(rows == (wave ? 5 : 0));
    const auto arguments =
        snake_figure_arguments("r'\nsystem 'touch " + pwned + "'\n#", true, modes);
    REQUIRE(arguments.size() == 6);
    CHECK((arguments[2] == "-1") == !wave);
    CHECK(arguments[4] == "6");
    FigureRenderer renderer("test");
    REQUIRE(renderer.render_script(dir, "snake.gp", snake_figure_script(), arguments));
    CHECK(renderer.finish());
    CHECK(std::filesystem::file_size(dir + "/snake.png") > 10000);
    const std::string svg = text_of(dir + "/snake.svg");
    CHECK(svg.find("PCA spectrum") != std::string::npos);
    CHECK(svg.find("path of the middle segment") != std::string::npos);
    CHECK(svg.find("lags along the chain") != std::string::npos);
    CHECK(svg.find(wave ? "longest wave mode 0-120 s" : "no wave mode") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(pwned));
    std::filesystem::remove_all(dir);
  }
  CHECK(snake_figure_script().find("system") == std::string::npos);
  CHECK(snake_figure_script().find('@') == std::string::npos);  // no macros
}

// The snakes' reported measures: a pure travelling wave is two components and one line; joints
// moving on their own hold no mode, so only the whole run's share is left, near 2 / n.
TEST_CASE("TheSnakesMeasuresReportTheWavesComponentsAndPeak", "[monitor][snake]") {
  const auto measure = [](const std::vector<Measure>& list, const std::string& name) {
    for (const auto& m : list) {
      if (m.name == name) return m.value;
    }
    FAIL("no measure " << name);
    return 0.0;
  };
  const std::string dir = snake_run("snake_measures_wave", true);
  const auto wave = snake_measures(snake_modes(dir, 1));
  CHECK(measure(wave, "wave_leading_share") > 0.99);
  CHECK(measure(wave, "wave_peak_power_share") > 0.95);
  CHECK(measure(wave, "held_peak_power_share") > 0.95);
  CHECK(measure(wave, "run_leading_share") > 0.99);
  // Shifting a pure sine in time leaves a pure sine: the time-shifted joints are two components
  // too. The surrogate tells coupling only where the joints' motion has a spread spectrum.
  CHECK(measure(wave, "wave_independent_leading_share") > 0.99);
  std::filesystem::remove_all(dir);
  const std::string other = snake_run("snake_measures_noise", false);
  const auto noise = snake_measures(snake_modes(other, 1));
  CHECK(measure(noise, "wave_leading_share") == 0.0);
  CHECK(measure(noise, "wave_peak_power_share") == 0.0);
  CHECK(measure(noise, "run_leading_share") == Approx(2.0 / 6).margin(0.05));
  std::filesystem::remove_all(other);
}
