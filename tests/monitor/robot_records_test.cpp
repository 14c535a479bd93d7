#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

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
    RobotRecords records(dir, 2, 1, 10.0);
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
  const std::string script = figure_script(in);
  CHECK(script.find("spectrogram_sensors.png") != std::string::npos);
  CHECK(script.find("spectrogram_x1.csv") != std::string::npos);
  CHECK(script.find("det_A.png") != std::string::npos);
  CHECK(script.find("spectrogram_motors.png") == std::string::npos);  // no data: not drawn
  CHECK(script.find("trajectory.png") == std::string::npos);
  std::filesystem::remove_all("robot_records_test");
}
