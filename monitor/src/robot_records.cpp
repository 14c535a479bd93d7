// SPDX-License-Identifier: Apache-2.0
#include "hk/monitor/robot_records.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "hk/common/library_log.hpp"
#include "hk/common/robot_name.hpp"

namespace hk::monitor {
namespace {

namespace fs = std::filesystem;

void make_dirs(const std::string& dir) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw std::runtime_error("cannot create directory " + dir + ": " + error.message());
}

// The robot's own folder must be a folder, not a symbolic link planted in --out (the records
// would land wherever it points).
void refuse_symlink(const std::string& dir) {
  std::error_code error;
  if (fs::is_symlink(fs::symlink_status(dir, error))) {
    throw std::runtime_error(dir + " is a symbolic link: refused (records go only into --out)");
  }
}

// fopen without following a symbolic link at `path` (O_NOFOLLOW): a link planted in the robot's
// folder cannot redirect a record. `append`: "a", else "w" (truncated).
FILE* open_record(const std::string& path, bool append) {
  const int flags = O_WRONLY | O_CREAT | O_NOFOLLOW | O_CLOEXEC | (append ? O_APPEND : O_TRUNC);
  const int fd = ::open(path.c_str(), flags, 0644);
  if (fd < 0) return nullptr;
  FILE* f = ::fdopen(fd, append ? "a" : "w");
  if (f == nullptr) ::close(fd);
  return f;
}

void values(FILE* f, const double* v, int count) {
  for (int i = 0; i < count; ++i) std::fprintf(f, ",%.10g", v[i]);
}

bool has_entries(const std::string& dir) {
  std::error_code error;
  return fs::is_directory(dir, error) && !fs::is_empty(dir, error) && !error;
}

// Renames an earlier run's folder to DIR.K, the first free K.
void keep_earlier_run(const std::string& dir) {
  refuse_symlink(dir);
  if (!has_entries(dir)) return;
  for (int k = 1; k <= RobotRecords::kMaxEarlierRuns; ++k) {
    const std::string kept = dir + "." + std::to_string(k);
    std::error_code error;
    if (fs::exists(kept, error) || error) continue;
    fs::rename(dir, kept, error);
    if (error) {
      throw std::runtime_error("cannot keep the earlier records " + dir + " as " + kept + ": " +
                               error.message());
    }
    return;
  }
  throw std::runtime_error("cannot keep the earlier records " + dir + ": " +
                           std::to_string(RobotRecords::kMaxEarlierRuns) +
                           " earlier runs are kept already (clean up the folder)");
}

}  // namespace

std::string channel_name(SpectrumKind kind, int index) {
  return (kind == SpectrumKind::kSensors ? "x" : "y") + std::to_string(index);
}

RobotRecords::RobotRecords(const std::string& root, const std::string& robot, int sensors,
                           int motors, double max_hz)
    : dir_(hk::common::robot_directory(root, robot)), n_(sensors), m_(motors), max_hz_(max_hz) {
  make_dirs(root);
  keep_earlier_run(dir_);
  make_dirs(dir_);
  refuse_symlink(dir_);
  std::string xs, ys, dx, dy;
  for (int i = 0; i < n_; ++i) {
    xs += ",x" + std::to_string(i);
    dx += ",x" + std::to_string(i) + "_hz,x" + std::to_string(i) + "_power";
  }
  for (int j = 0; j < m_; ++j) {
    ys += ",y" + std::to_string(j);
    dy += ",y" + std::to_string(j) + "_hz,y" + std::to_string(j) + "_power";
  }
  std::string state = "step,seq,t,E,xi_norm,det_A,sv_ratio";
  const int k = std::min(n_, m_);
  for (int i = 0; i < k; ++i) state += ",sv" + std::to_string(i);
  for (int i = 0; i < n_; ++i)
    for (int j = 0; j < m_; ++j) state += ",A_" + std::to_string(i) + "_" + std::to_string(j);
  for (int i = 0; i < m_; ++i)
    for (int j = 0; j < n_; ++j) state += ",C_" + std::to_string(i) + "_" + std::to_string(j);
  for (int i = 0; i < m_; ++i) state += ",h" + std::to_string(i);
  for (int i = 0; i < n_; ++i) state += ",b" + std::to_string(i);
  state += ",learn_controller,learn_model,frozen";
  sensors_ = open("sensors.csv", "seq,t" + xs);
  motors_ = open("motors.csv", "seq,t" + ys);
  state_ = open("state.csv", state);
  pose_ = open("pose.csv", "seq,t,px,py,pz,radius,speed,qw,qx,qy,qz,wx,wy,wz");
  health_ = open("health.csv",
                 "wall_s,daemon,steps,rate_hz,overruns,deadline_misses,rejected_frames,"
                 "wakeup_p50_us,wakeup_p99_us,wakeup_max_us,learning_frozen");
  dominant_sensors_ = open("dominant_sensors.csv", "t" + dx);
  dominant_motors_ = open("dominant_motors.csv", "t" + dy);
  for (int c = 0; c < n_ + m_; ++c) {
    const std::string name =
        c < n_ ? "spectrogram_x" + std::to_string(c) : "spectrogram_y" + std::to_string(c - n_);
    spectrogram_paths_.push_back(dir_ + "/" + name + ".csv");
    spectrogram_buffers_.push_back("t,f,power\n");
    append(spectrogram_paths_.back(), spectrogram_buffers_.back());
  }
}

void RobotRecords::append(const std::string& path, std::string& buffer) {
  if (buffer.empty()) return;
  FILE* f = open_record(path, true);
  if (f == nullptr) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  const bool ok = std::fwrite(buffer.data(), 1, buffer.size(), f) == buffer.size();
  if (std::fclose(f) != 0 || !ok) {
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  }
  buffer.clear();
}

RobotRecords::~RobotRecords() {
  for (std::size_t c = 0; c < spectrogram_paths_.size(); ++c) {
    try {
      append(spectrogram_paths_[c], spectrogram_buffers_[c]);
    } catch (const std::exception& e) {
      hk::common::library_log(hk::common::LogLevel::kError, "hk-monitor: %s", e.what());
    }
  }
  for (FILE* f : files_) std::fclose(f);
}

FILE* RobotRecords::open(const std::string& name, const std::string& header) {
  const std::string path = dir_ + "/" + name;
  FILE* f = open_record(path, false);
  if (f == nullptr) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  files_.push_back(f);
  std::fprintf(f, "%s\n", header.c_str());
  return f;
}

void RobotRecords::sensors(std::uint64_t seq, double t, const double* x) {
  std::fprintf(sensors_, "%llu,%.10g", static_cast<unsigned long long>(seq), t);
  values(sensors_, x, n_);
  std::fputc('\n', sensors_);
}

void RobotRecords::motors(std::uint64_t seq, double t, const double* y) {
  std::fprintf(motors_, "%llu,%.10g", static_cast<unsigned long long>(seq), t);
  values(motors_, y, m_);
  std::fputc('\n', motors_);
}

void RobotRecords::state(const StateRecord& s, const ModelMatrixSummary& model) {
  std::fprintf(state_, "%llu,%llu,%.10g,%.10g,%.10g,%.10g,%.10g",
               static_cast<unsigned long long>(s.step), static_cast<unsigned long long>(s.seq), s.t,
               s.E, s.xi_norm, model.det, model.smallest_over_largest);
  values(state_, model.singular_values.data(), static_cast<int>(model.singular_values.size()));
  values(state_, s.A, n_ * m_);
  values(state_, s.C, m_ * n_);
  values(state_, s.h, m_);
  values(state_, s.b, n_);
  std::fprintf(state_, ",%d,%d,%d\n", s.learn_controller ? 1 : 0, s.learn_model ? 1 : 0,
               s.frozen ? 1 : 0);
}

void RobotRecords::pose(const PoseRecord& r) {
  const double *p = r.position, *q = r.orientation, *v = r.velocity, *w = r.angular_velocity;
  std::fprintf(pose_,
               "%llu,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,"
               "%.10g\n",
               static_cast<unsigned long long>(r.seq), r.t, p[0], p[1], p[2],
               std::sqrt(p[0] * p[0] + p[1] * p[1]),
               std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), q[0], q[1], q[2], q[3], w[0],
               w[1], w[2]);
}

void RobotRecords::health(const HealthRecord& h) {
  std::fprintf(health_, "%.3f,%d,%llu,%.6g,%llu,%llu,%llu,%.6g,%.6g,%.6g,%d\n", h.wall_s, h.daemon,
               static_cast<unsigned long long>(h.steps), h.rate_hz,
               static_cast<unsigned long long>(h.overruns),
               static_cast<unsigned long long>(h.deadline_misses),
               static_cast<unsigned long long>(h.rejected_frames), h.wakeup_p50_us, h.wakeup_p99_us,
               h.wakeup_max_us, h.learning_frozen ? 1 : 0);
}

void RobotRecords::spectra(SpectrumKind kind, const RobotAnalysis& analysis) {
  const auto& stft = analysis.spectra(kind);
  const double t = analysis.spectrum_time_s(kind);
  FILE* dominant = kind == SpectrumKind::kSensors ? dominant_sensors_ : dominant_motors_;
  const std::size_t first = kind == SpectrumKind::kSensors ? 0 : static_cast<std::size_t>(n_);
  char row[96];
  std::fprintf(dominant, "%.10g", t);
  for (std::size_t c = 0; c < stft.size(); ++c) {
    const ShortTimeFourier& s = *stft[c];
    std::fprintf(dominant, ",%.10g,%.10g", s.dominant_hz(), s.dominant_power());
    std::string& grid = spectrogram_buffers_[first + c];
    for (std::size_t k = 0; k < s.power().size() && s.bin_hz(k) <= max_hz_; ++k) {
      const int len =
          std::snprintf(row, sizeof row, "%.10g,%.10g,%.10g\n", t, s.bin_hz(k), s.power()[k]);
      grid.append(row, static_cast<std::size_t>(len));
    }
    grid += '\n';
    if (grid.size() > kSpectrogramBuffer) append(spectrogram_paths_[first + c], grid);
  }
  std::fputc('\n', dominant);
}

void RobotRecords::flush() {
  for (FILE* f : files_) std::fflush(f);
  for (std::size_t c = 0; c < spectrogram_paths_.size(); ++c) {
    append(spectrogram_paths_[c], spectrogram_buffers_[c]);
  }
}

}  // namespace hk::monitor
