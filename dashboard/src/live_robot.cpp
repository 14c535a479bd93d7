// SPDX-License-Identifier: Apache-2.0
#include "hk/dashboard/live_robot.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include <nlohmann/json.hpp>

namespace hk::dashboard {
namespace {

constexpr int kModelColumns = 6;  // t, det A, sigma_min, sigma_max, E, |xi|
constexpr int kPathColumns = 3;   // t, x, y

// Column c of a row-major table of `columns` values per row.
nlohmann::json column(const std::vector<double>& rows, int columns, int c) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = static_cast<std::size_t>(c); i < rows.size();
       i += static_cast<std::size_t>(columns)) {
    out.push_back(rows[i]);
  }
  return out;
}

}  // namespace

LiveRobot::LiveRobot(std::string name, int sensors, int motors, std::size_t max_samples)
    : name_(std::move(name)), n_(sensors), m_(motors), max_(max_samples) {
  if (n_ < 1 || m_ < 1 || max_ < 1) {
    throw std::invalid_argument("a live robot needs n, m >= 1 and room for one sample");
  }
  const auto reserve = [this](Series& s, int columns) {
    s.seq.reserve(max_);
    s.values.reserve(max_ * static_cast<std::size_t>(columns));
  };
  reserve(sensors_, n_ + 1);
  reserve(motors_, m_);
  reserve(model_, kModelColumns);
  reserve(path_, kPathColumns);
  answers_.reserve(kMaxAnswersPerFrame);
  for (Spectra* sp : {&sensor_spectra_, &motor_spectra_}) {
    const int channels = sp == &sensor_spectra_ ? n_ : m_;
    sp->t.reserve(kMaxColumnsPerFrame);
    sp->power.reserve(kMaxColumnsPerFrame * static_cast<std::size_t>(channels * kMaxBins));
  }
  A_.assign(static_cast<std::size_t>(n_ * m_), 0.0);
  C_.assign(static_cast<std::size_t>(n_ * m_), 0.0);
}

bool LiveRobot::room(Series& s) const {
  if (s.seq.size() < max_) return true;
  ++s.dropped;
  return false;
}

void LiveRobot::sensors(std::uint64_t seq, double t, const double* x, std::uint64_t stamp_ns) {
  if (!room(sensors_)) return;
  if (sensors_.seq.empty()) first_stamp_ns_ = stamp_ns;
  last_stamp_ns_ = stamp_ns;
  sensors_.seq.push_back(seq);
  sensors_.values.push_back(t);
  sensors_.values.insert(sensors_.values.end(), x, x + n_);
}

void LiveRobot::motors(std::uint64_t seq, const double* y) {
  if (!room(motors_)) return;
  motors_.seq.push_back(seq);
  motors_.values.insert(motors_.values.end(), y, y + m_);
}

void LiveRobot::model(const ModelSample& s) {
  if (s.A != nullptr && s.C != nullptr) {
    A_.assign(s.A, s.A + n_ * m_);
    C_.assign(s.C, s.C + n_ * m_);
    have_matrices_ = true;
  }
  learn_controller_ = s.learn_controller;
  learn_model_ = s.learn_model;
  frozen_ = s.frozen;
  if (!room(model_)) return;
  model_.seq.push_back(s.step);
  for (double v : {s.t, s.det_A, s.sigma_min, s.sigma_max, s.E, s.xi_norm}) {
    model_.values.push_back(v);
  }
}

void LiveRobot::pose(double t, double x_m, double y_m) {
  if (path_seen_++ % path_stride_ != 0) {
    ++path_.dropped;
    return;
  }
  if (path_.seq.size() >= max_) {  // every other one kept, in place (no allocation)
    std::size_t kept = 0;
    for (std::size_t i = 0; i < path_.seq.size(); i += 2, ++kept) {
      for (int c = 0; c < kPathColumns; ++c) {
        path_.values[kept * kPathColumns + c] = path_.values[i * kPathColumns + c];
      }
    }
    path_.dropped += path_.seq.size() - kept;
    path_.seq.resize(kept);
    path_.values.resize(kept * kPathColumns);
    path_stride_ *= 2;
  }
  path_.seq.push_back(0);
  for (double v : {t, x_m, y_m}) path_.values.push_back(v);
}

void LiveRobot::spectrum(bool motors, double t, const double* powers, int bins, double bin_hz) {
  add_column(motors ? motor_spectra_ : sensor_spectra_, motors ? m_ : n_, t, powers, bins, bin_hz);
}

void LiveRobot::add_column(Spectra& s, int channels, double t, const double* powers, int bins,
                           double bin_hz) {
  if (bins < 1 || !(bin_hz > 0)) return;
  const int kept = std::min(bins, kMaxBins);
  if (kept != s.bins || bin_hz != s.bin_hz) {  // the sample rate was fixed anew: start over
    s.t.clear();
    s.power.clear();
    s.bins = kept;
    s.bin_hz = bin_hz;
  }
  if (s.t.size() >= kMaxColumnsPerFrame) {
    ++s.dropped;
    return;
  }
  s.t.push_back(t);
  for (int c = 0; c < channels; ++c) {
    const double* channel = powers + static_cast<std::ptrdiff_t>(c) * bins;
    s.power.insert(s.power.end(), channel, channel + kept);
  }
}

void LiveRobot::parameter(const ParameterAnswer& answer) {
  const auto known = in_force_.find(answer.name);
  const bool change = answer.applied && !answer.listing &&
                      (known == in_force_.end() || known->second != answer.value);
  if (answer.applied && (in_force_.size() < kMaxParameters || known != in_force_.end())) {
    in_force_[answer.name] = answer.value;
  }
  if (answers_.size() >= kMaxAnswersPerFrame) {
    ++dropped_answers_;
    return;
  }
  answers_.emplace_back(answer, change);
}

void LiveRobot::health(const std::string& daemon, const DaemonHealthView& h) {
  if (daemon != "plant" && daemon != "controller") return;
  health_[daemon] = h;
  health_news_ = true;
}

bool LiveRobot::has_news() const {
  return !sensors_.seq.empty() || !motors_.seq.empty() || !model_.seq.empty() ||
         !path_.seq.empty() || !sensor_spectra_.t.empty() || !motor_spectra_.t.empty() ||
         !answers_.empty() || health_news_;
}

std::string LiveRobot::frame_json() {
  nlohmann::json f = {{"type", "robot"}, {"robot", name_}, {"n", n_}, {"m", m_}};
  auto& s = f["sensors"];
  s["seq"] = sensors_.seq;
  s["t"] = column(sensors_.values, n_ + 1, 0);
  s["stamp_first_ns"] = first_stamp_ns_;
  s["stamp_last_ns"] = last_stamp_ns_;
  s["x"] = nlohmann::json::array();
  for (int i = 0; i < n_; ++i) s["x"].push_back(column(sensors_.values, n_ + 1, i + 1));
  auto& y = f["motors"];
  y["seq"] = motors_.seq;
  y["y"] = nlohmann::json::array();
  for (int j = 0; j < m_; ++j) y["y"].push_back(column(motors_.values, m_, j));
  auto& model = f["model"];
  model["step"] = model_.seq;
  const char* names[kModelColumns] = {"t", "det_A", "sigma_min", "sigma_max", "E", "xi"};
  for (int c = 0; c < kModelColumns; ++c) model[names[c]] = column(model_.values, kModelColumns, c);
  if (have_matrices_) f["matrices"] = {{"A", A_}, {"C", C_}};
  f["learning"] = {{"controller", learn_controller_}, {"model", learn_model_}, {"frozen", frozen_}};
  for (const bool motors : {false, true}) {
    const Spectra& sp = motors ? motor_spectra_ : sensor_spectra_;
    const int channels = motors ? m_ : n_;
    nlohmann::json power = nlohmann::json::array();
    const std::size_t column = static_cast<std::size_t>(channels * sp.bins);
    for (int c = 0; c < channels; ++c) {
      nlohmann::json columns = nlohmann::json::array();
      for (std::size_t k = 0; k < sp.t.size(); ++k) {
        const auto first =
            sp.power.begin() +
            static_cast<std::ptrdiff_t>(k * column + static_cast<std::size_t>(c * sp.bins));
        columns.push_back(std::vector<double>(first, first + sp.bins));
      }
      power.push_back(std::move(columns));
    }
    f["spectra"][motors ? "motors" : "sensors"] = {
        {"t", sp.t}, {"bin_hz", sp.bin_hz}, {"bins", sp.bins}, {"power", std::move(power)}};
  }
  f["path"] = {{"t", column(path_.values, kPathColumns, 0)},
               {"x", column(path_.values, kPathColumns, 1)},
               {"y", column(path_.values, kPathColumns, 2)}};
  auto& params = f["params"];
  params["answers"] = nlohmann::json::array();
  for (const auto& [a, change] : answers_) {
    params["answers"].push_back({{"step", a.step},
                                 {"t", a.t},
                                 {"name", a.name},
                                 {"result", a.result},
                                 {"value", a.value},
                                 {"reason", a.reason},
                                 {"applied", a.applied},
                                 {"listing", a.listing},
                                 {"change", change}});
  }
  params["in_force"] = in_force_;
  answers_.clear();
  if (health_news_) {
    auto& health = f["health"];
    for (const auto& [daemon, h] : health_) {
      health[daemon] = {{"steps", h.steps},
                        {"rate_hz", h.rate_hz},
                        {"deadline_misses", h.deadline_misses},
                        {"overruns", h.overruns},
                        {"rejected_frames", h.rejected_frames},
                        {"wakeup_p99_us", h.wakeup_p99_us},
                        {"learning_frozen", h.learning_frozen},
                        {"note", h.note}};
    }
  }
  f["dropped"] = {{"sensors", sensors_.dropped},
                  {"motors", motors_.dropped},
                  {"model", model_.dropped},
                  {"path", path_.dropped},
                  {"spectra", sensor_spectra_.dropped + motor_spectra_.dropped},
                  {"params", dropped_answers_}};
  for (Series* series : {&sensors_, &motors_, &model_, &path_}) {
    series->seq.clear();
    series->values.clear();
  }
  path_seen_ = 0;
  path_stride_ = 1;
  for (Spectra* sp : {&sensor_spectra_, &motor_spectra_}) {
    sp->t.clear();
    sp->power.clear();
  }
  health_news_ = false;
  return f.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace hk::dashboard
