// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "hk/monitor/figure_renderer.hpp"
#include "hk/monitor/figure_script.hpp"
#include "hk/monitor/record_table.hpp"
#include "hk/monitor/robot_records.hpp"

using namespace hk::monitor;

TEST_CASE("RecordsReadBackAsTheyWereWritten", "[monitor][records]") {
  const std::string dir = "robot_records_test/r1";
  std::filesystem::remove_all("robot_records_test");
  AnalysisSettings settings;
  settings.sensors = {1.0, 0.5};
  settings.motors = {1.0, 0.5};
  RobotAnalysis analysis(2, 1, settings);
  {
    RobotRecords records("robot_records_test", "r1", 2, 1, 10.0);
    for (std::uint64_t k = 0; k < 200; ++k) {
      const double t = 0.02 * static_cast<double>(k);
      const double x[2] = {std::sin(6.283185307179586 * 3 * t), 0.25};
      const double y[1] = {-0.5};
      if (analysis.add_sensors(k, t, x, 2)) records.spectra(SpectrumKind::kSensors, analysis);
      records.sensors(k, t, x);
      records.motors(k, t, y);
    }
    const double A[2] = {0.5, 0.25}, C[2] = {1, 2}, h[1] = {0.1}, b[2] = {0, 0};
    analysis.add_model(A, 2, 1);
    StateRecord s;
    s.step = 7;
    s.t = 0.14;
    s.A = A;
    s.C = C;
    s.h = h;
    s.b = b;
    s.learn_controller = true;
    records.state(s, analysis.model());
    records.flush();
  }
  const RecordTable sensors = RecordTable::load(dir + "/sensors.csv");
  CHECK(sensors.rows() == 200);
  CHECK(sensors.column("x1")[17] == 0.25);
  const RecordTable dominant = RecordTable::load(dir + "/dominant_sensors.csv");
  CHECK(dominant.rows() == (200 - 50) / 25 + 1);
  CHECK(dominant.column("x0_hz").back() == Approx(3.0));
  const RecordTable grid = RecordTable::load(dir + "/spectrogram_x0.csv");
  CHECK(grid.rows() == dominant.rows() * 11);  // bins 0, 1, ..., 10 Hz (1 s windows)
  const RecordTable state = RecordTable::load(dir + "/state.csv");
  CHECK(state.column("A_0_0")[0] == 0.5);
  CHECK(state.column("C_0_1")[0] == 2);
  CHECK(state.column("det_A")[0] == Approx(std::hypot(0.5, 0.25)));
  CHECK(state.column("learn_controller")[0] == 1);

  FigureInputs in;
  in.dir = dir;
  in.robot = "r1";
  in.sensors = 2;
  in.motors = 1;
  in.sensor_spectra = in.state = true;
  FigureRenderer renderer("test");
  REQUIRE(renderer.render(in));
  REQUIRE(renderer.finish());
  CHECK(std::filesystem::file_size(dir + "/spectrogram_sensors.png") > 1000);
  CHECK(std::filesystem::file_size(dir + "/det_A.png") > 1000);
  CHECK(std::filesystem::exists(dir + "/model_controller.png"));
  CHECK_FALSE(std::filesystem::exists(dir + "/spectrogram_motors.png"));  // no data: not drawn
  CHECK_FALSE(std::filesystem::exists(dir + "/trajectory.png"));
  std::filesystem::remove_all("robot_records_test");
}

// Fig. 1 marks where controller learning is switched on (step 4550); a run with learning on from
// its first record has no such switch, and a C frozen later is marked too.
TEST_CASE("TheModelFigureMarksTheSwitchesOfControllerLearning", "[monitor][records]") {
  const auto draw = [](const std::string& root, int on_from, int off_from) {
    std::filesystem::remove_all(root);
    {
      RobotRecords records(root, "r", 2, 2, 10.0);
      RobotAnalysis analysis(2, 2, AnalysisSettings{});
      const double A[4] = {1, 0, 0, 1}, C[4] = {0.6, 0.6, 0.6, 0.6}, h[2] = {0, 0}, b[2] = {0, 0};
      analysis.add_model(A, 2, 2);
      for (int k = 0; k < 100; ++k) {
        const double y[2] = {0.1 * k, -0.1 * k};
        records.motors(static_cast<std::uint64_t>(k), 0.02 * k, y);
        StateRecord s;
        s.step = s.seq = static_cast<std::uint64_t>(k);
        s.t = 0.02 * k;
        s.A = A;
        s.C = C;
        s.h = h;
        s.b = b;
        s.learn_controller = k >= on_from && k < off_from;
        records.state(s, analysis.model());
      }
      records.flush();
    }
    FigureInputs in;
    in.dir = root + "/r";
    in.robot = "r";
    in.sensors = in.motors = 2;
    in.state = in.motor_values = in.svg = true;
    FigureRenderer renderer("test");
    REQUIRE(renderer.render(in));
    REQUIRE(renderer.finish());
    std::ifstream f(in.dir + "/model_controller.svg");
    const std::string svg{std::istreambuf_iterator<char>(f), {}};
    std::filesystem::remove_all(root);
    return svg;
  };
  const std::string switched = draw("figure_switch_test", 40, 1000);
  CHECK(switched.find("controller learning on") != std::string::npos);
  CHECK(switched.find("controller learning off") == std::string::npos);
  const std::string from_start = draw("figure_switch_test", 0, 1000);
  CHECK_FALSE(from_start.empty());
  CHECK(from_start.find("controller learning on") == std::string::npos);
  const std::string frozen = draw("figure_switch_test", 40, 70);
  CHECK(frozen.find("controller learning on") != std::string::npos);
  CHECK(frozen.find("controller learning off") != std::string::npos);
}

// Issue 12, finding 1: a robot name that was pasted into the script ran a command. The script is
// now fixed text and the name only a string argument: gnuplot must draw it as a title, run nothing.
TEST_CASE("FiguresRunNothingFromAHostileRobotName", "[monitor][records][hostile]") {
  std::filesystem::remove_all("figure_injection_test");
  const std::string dir = "figure_injection_test/r";
  {
    RobotRecords records("figure_injection_test", "r", 1, 1, 10.0);
    for (std::uint64_t k = 0; k < 10; ++k) {
      const double x[1] = {0.1 * static_cast<double>(k)}, y[1] = {0.5};
      records.sensors(k, 0.02 * static_cast<double>(k), x);
      records.motors(k, 0.02 * static_cast<double>(k), y);
    }
    records.flush();
  }
  const std::string pwned = std::filesystem::absolute("figure_injection_test/PWNED").string();
  for (const std::string& name :
       {"a'\nsystem 'touch " + pwned + "'\n#", "a\"\nsystem \"touch " + pwned + "\"\n#",
        "@ARG0 `touch " + pwned + "`", "a'; system('touch " + pwned + "'); b='"}) {
    FigureInputs in;
    in.dir = dir;
    in.robot = name;
    in.sensors = in.motors = 1;
    in.motor_values = true;
    FigureRenderer renderer("test");
    REQUIRE(renderer.render(in));
    CHECK(renderer.finish());
    CHECK(std::filesystem::exists(dir + "/model_controller.png"));
    CHECK_FALSE(std::filesystem::exists(pwned));
  }
  CHECK(figure_script().find("system") == std::string::npos);
  CHECK(figure_script().find('@') == std::string::npos);  // no macros
  std::filesystem::remove_all("figure_injection_test");
}

// The panels are titled for what the channels measure; only a known set's word reaches gnuplot.
TEST_CASE("FigureTitlesNameTheChannelsOfAKnownSetOnly", "[monitor][records][hostile]") {
  FigureInputs in;
  in.robot = "r";
  in.channel_names = "vertical";
  CHECK(figure_arguments(in).back() == "16 png vertical");
  in.svg = true;
  in.channel_names = "ir";
  CHECK(figure_arguments(in).back() == "16 svg ir");
  for (const std::string bad : {"", "Vertical", "ir x", "a'; system('id'); b='"}) {
    in.channel_names = bad;
    CHECK(figure_arguments(in).back() == "16 svg -");
  }
  std::filesystem::remove_all("figure_names_test");
  {
    RobotRecords records("figure_names_test", "r", 6, 3, 10.0);
    for (std::uint64_t k = 0; k < 10; ++k) {
      const double x[6] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6}, y[3] = {0.5, -0.5, 0.1};
      records.sensors(k, 0.02 * static_cast<double>(k), x);
      records.motors(k, 0.02 * static_cast<double>(k), y);
    }
    records.flush();
  }
  in.dir = "figure_names_test/r";
  for (const std::string kind : {"x", "y"}) {  // a small spectrogram per channel
    for (int c = 0; c < (kind == "x" ? 6 : 3); ++c) {
      std::ofstream grid(in.dir + "/spectrogram_" + kind + std::to_string(c) + ".csv");
      grid << "t,f,power\n";
      for (int w = 0; w < 4; ++w) {
        for (int b = 0; b < 4; ++b) grid << w << ',' << b << ',' << 1 + w + b << '\n';
        grid << '\n';
      }
    }
  }
  in.sensors = 6;
  in.motors = 3;
  in.sensor_spectra = in.motor_spectra = true;
  in.svg = true;
  in.channel_names = "ir";
  FigureRenderer renderer("test");
  REQUIRE(renderer.render(in));
  CHECK(renderer.finish());
  const auto text = [](const std::string& path) {
    std::ifstream f(path);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  const std::string sensors = text(in.dir + "/spectrogram_sensors.svg");
  CHECK(sensors.find("x0: IR +x") != std::string::npos);
  CHECK(sensors.find("x5: IR -z") != std::string::npos);
  CHECK(text(in.dir + "/spectrogram_motors.svg").find("y1: mass on the body y axis") !=
        std::string::npos);
  std::filesystem::remove_all("figure_names_test");
}

TEST_CASE("RecordsStayUnderTheRootAndKeepEarlierRuns", "[monitor][records][hostile]") {
  std::filesystem::remove_all("records_root_test");
  CHECK_THROWS_AS(RobotRecords("records_root_test", "../../X", 1, 1, 10.0), std::invalid_argument);
  CHECK_THROWS_AS(RobotRecords("records_root_test", "..", 1, 1, 10.0), std::invalid_argument);
  CHECK_FALSE(std::filesystem::exists("X"));
  const double x[1] = {1.0};
  { RobotRecords("records_root_test", "r", 1, 1, 10.0).sensors(0, 0.0, x); }
  { RobotRecords("records_root_test", "r", 1, 1, 10.0).sensors(1, 0.5, x); }
  { RobotRecords("records_root_test", "r", 1, 1, 10.0); }
  CHECK(RecordTable::load("records_root_test/r.1/sensors.csv").column("seq")[0] == 0);
  CHECK(RecordTable::load("records_root_test/r.2/sensors.csv").column("seq")[0] == 1);
  CHECK(RecordTable::load("records_root_test/r/sensors.csv").rows() == 0);
  std::filesystem::remove_all("records_root_test");
}

TEST_CASE("A robot with 128 + 128 channels holds seven descriptors",
          "[monitor][records][hostile]") {
  std::filesystem::remove_all("records_fd_test");
  const auto open_fds = [] {
    return std::distance(std::filesystem::directory_iterator("/proc/self/fd"),
                         std::filesystem::directory_iterator{});
  };
  const auto before = open_fds();
  {
    RobotRecords records("records_fd_test", "big", 128, 128, 10.0);
    CHECK(open_fds() - before == 7);
  }
  CHECK(open_fds() == before);
  CHECK(std::filesystem::exists("records_fd_test/big/spectrogram_y127.csv"));
  std::filesystem::remove_all("records_fd_test");
}

TEST_CASE("ASymbolicLinkPlantedInOutRedirectsNoRecord", "[monitor][records][hostile]") {
  namespace fs = std::filesystem;
  fs::remove_all("records_symlink_test");
  fs::create_directories("records_symlink_test/elsewhere");
  fs::create_directories("records_symlink_test/out");
  // OUT/r1 is a link to a folder outside OUT: refused, nothing written there.
  fs::create_directory_symlink(fs::absolute("records_symlink_test/elsewhere"),
                               "records_symlink_test/out/r1");
  CHECK_THROWS_WITH(RobotRecords("records_symlink_test/out", "r1", 2, 1, 10.0),
                    Catch::Contains("symbolic link"));
  CHECK(fs::is_empty("records_symlink_test/elsewhere"));
  // OUT/r2/sensors.csv is a link to a file outside: not followed (the records cannot be opened).
  fs::create_directories("records_symlink_test/out/r2");
  {
    std::FILE* victim = std::fopen("records_symlink_test/victim.txt", "w");
    std::fputs("keep me\n", victim);
    std::fclose(victim);
  }
  fs::create_symlink(fs::absolute("records_symlink_test/victim.txt"),
                     "records_symlink_test/out/r2/sensors.csv");
  // The earlier run's folder (with the link in it) is kept as r2.1, and the new records go to a
  // fresh r2; the victim is untouched either way.
  { RobotRecords records("records_symlink_test/out", "r2", 2, 1, 10.0); }
  std::FILE* victim = std::fopen("records_symlink_test/victim.txt", "r");
  char line[32] = {};
  REQUIRE(victim != nullptr);
  CHECK(std::fgets(line, sizeof line, victim) != nullptr);
  std::fclose(victim);
  CHECK(std::string(line) == "keep me\n");
  fs::remove_all("records_symlink_test");
}
