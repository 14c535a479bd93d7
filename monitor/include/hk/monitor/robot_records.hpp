// SPDX-License-Identifier: Apache-2.0
#pragma once
// The monitor's CSV logs of one robot, in ROOT/ROBOT/ (created if missing; ROBOT must be a robot
// name, hk/common/robot_name.hpp, so the folder stays under ROOT). Earlier records are kept: a
// folder that already holds files is first renamed ROOT/ROBOT.1 (or .2, ..., the first free one up
// to kMaxEarlierRuns). Every file starts with a header line; values are written with 10 significant
// digits. Times are simulated seconds.
//   sensors.csv            seq,t,x0..x{n-1}
//   motors.csv             seq,t,y0..y{m-1}
//   state.csv              step,seq,t,E,xi_norm,det_A,sv_ratio,sv0..,A_i_j..,C_i_j..,h..,b..,
//                          learn_controller,learn_model,frozen   (A n x m, C m x n, row-major)
//   pose.csv               seq,t,px,py,pz,radius,speed,qw,qx,qy,qz,wx,wy,wz
//                          (radius = sqrt(px^2 + py^2); q the body-to-world unit quaternion,
//                          w the angular velocity in world coordinates, rad/s)
//   health.csv             wall_s,daemon,steps,rate_hz,overruns,deadline_misses,rejected_frames,
//                          wakeup_p50_us,wakeup_p99_us,wakeup_max_us,learning_frozen
//                          (every hk/health sample of the robot's plant and controller; daemon is
//                          0 plant, 1 controller, 2 other; wall_s since the monitor started)
//   dominant_sensors.csv   t,x0_hz,x0_power,...                 (one row per STFT hop)
//   dominant_motors.csv    t,y0_hz,y0_power,...
//   spectrogram_x0.csv ... t,f,power rows up to max_hz, a blank line after each window (the
//                          grid layout of gnuplot's pm3d): the matrices of Fig. 2-5
// Open files per robot: the seven logs above. The spectrogram files are buffered in memory and
// appended (opened and closed again) by flush(), or when a buffer passes kSpectrogramBuffer bytes,
// so a robot with 128 + 128 channels does not hold 263 descriptors. flush() makes everything
// written so far durable in the files.

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "hk/monitor/robot_analysis.hpp"

namespace hk::monitor {

struct StateRecord {
  std::uint64_t step = 0, seq = 0;
  double t = 0, E = 0, xi_norm = 0;
  const double* A = nullptr;  // n x m row-major
  const double* C = nullptr;  // m x n row-major
  const double* h = nullptr;  // m
  const double* b = nullptr;  // n
  bool learn_controller = false, learn_model = false, frozen = false;
};

// The plant's ground truth at sensor frame `seq` (PlantPose).
struct PoseRecord {
  std::uint64_t seq = 0;
  double t = 0;
  const double* position = nullptr;          // 3, m
  const double* orientation = nullptr;       // 4, w x y z
  const double* velocity = nullptr;          // 3, m/s
  const double* angular_velocity = nullptr;  // 3, rad/s, world coordinates
};

class RobotRecords {
 public:
  static constexpr int kMaxEarlierRuns = 1000;
  static constexpr std::size_t kSpectrogramBuffer = 1 << 18;

  // Throws std::invalid_argument when `robot` is not a robot name, std::runtime_error naming the
  // file or folder when one cannot be created (or every earlier-run name is taken).
  RobotRecords(const std::string& root, const std::string& robot, int sensors, int motors,
               double max_hz);
  ~RobotRecords();
  RobotRecords(const RobotRecords&) = delete;
  RobotRecords& operator=(const RobotRecords&) = delete;

  void sensors(std::uint64_t seq, double t, const double* x);
  void motors(std::uint64_t seq, double t, const double* y);
  void state(const StateRecord& s, const ModelMatrixSummary& model);
  void pose(const PoseRecord& p);
  struct HealthRecord {
    double wall_s = 0;
    int daemon = 2;
    std::uint64_t steps = 0, overruns = 0, deadline_misses = 0, rejected_frames = 0;
    double rate_hz = 0, wakeup_p50_us = 0, wakeup_p99_us = 0, wakeup_max_us = 0;
    bool learning_frozen = false;
  };
  void health(const HealthRecord& h);
  // The newest spectra of a kind (call when RobotAnalysis said they were updated).
  void spectra(SpectrumKind kind, const RobotAnalysis& analysis);
  void flush();

  const std::string& dir() const { return dir_; }

 private:
  FILE* open(const std::string& name, const std::string& header);
  void append(const std::string& path, std::string& buffer);

  std::string dir_;
  int n_, m_;
  double max_hz_;
  std::vector<FILE*> files_;
  FILE *sensors_, *motors_, *state_, *pose_, *health_, *dominant_sensors_, *dominant_motors_;
  std::vector<std::string> spectrogram_paths_, spectrogram_buffers_;  // x0.., then y0..
};

// Column names used above, also read back by the figures and the experiment signatures.
std::string channel_name(SpectrumKind kind, int index);  // "x3", "y0"

}  // namespace hk::monitor
