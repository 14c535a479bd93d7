// SPDX-License-Identifier: Apache-2.0
#include "hk/monitor/body_motion.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace hk::monitor {
namespace {

constexpr double kPi = 3.141592653589793;

using Vec = std::array<double, 3>;

Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec& a) { return std::sqrt(dot(a, a)); }

// The series' sample step (0 for fewer than two samples).
double step_of(const std::vector<double>& t) {
  return t.size() < 2 ? 0.0 : (t.back() - t.front()) / static_cast<double>(t.size() - 1);
}

// Samples per window (at least 1) from the series' step.
std::size_t samples_per_window(const std::vector<double>& t, double window_s) {
  const double step = step_of(t);
  if (step <= 0) return 1;
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(window_s / step)));
}

// The mean of v over each whole window.
std::vector<Vec> window_means(const std::vector<Vec>& v, std::size_t n) {
  std::vector<Vec> out;
  for (std::size_t k = 0; (k + 1) * n <= v.size(); ++k) {
    Vec s{};
    for (std::size_t i = k * n; i < (k + 1) * n; ++i) {
      for (int c = 0; c < 3; ++c) s[c] += v[i][c];
    }
    for (double& c : s) c /= static_cast<double>(n);
    out.push_back(s);
  }
  return out;
}

}  // namespace

std::array<double, 3> body_angular_velocity(const double q[4], const double w_world[3]) {
  // v' = v + 2 s (u x v) + 2 u x (u x v) rotates v by (s, u); R^T is the rotation by (s, -u).
  const Vec u{-q[1], -q[2], -q[3]};
  const Vec v{w_world[0], w_world[1], w_world[2]};
  Vec t = cross(u, v);
  for (double& c : t) c *= 2;
  const Vec ut = cross(u, t);
  return {v[0] + q[0] * t[0] + ut[0], v[1] + q[0] * t[1] + ut[1], v[2] + q[0] * t[2] + ut[2]};
}

double heading_rad(const double q[4]) {
  // The world x and y components of the body y axis R(q) e_y (the wheeled robot's axle), turned
  // by -pi/2: the forward direction, also when the body pitches about its axle.
  const double x = 2 * (q[1] * q[2] - q[0] * q[3]);
  const double y = 1 - 2 * (q[1] * q[1] + q[3] * q[3]);
  return std::atan2(-x, y);
}

std::vector<double> unwrap(const std::vector<double>& angle) {
  std::vector<double> out(angle.size());
  for (std::size_t i = 0; i < angle.size(); ++i) {
    if (i == 0) {
      out[i] = angle[i];
      continue;
    }
    double d = angle[i] - angle[i - 1];
    d -= 2 * kPi * std::round(d / (2 * kPi));
    out[i] = out[i - 1] + d;
  }
  return out;
}

std::vector<RollingMode> rolling_modes(const std::vector<double>& t, const std::vector<Vec>& w_body,
                                       const RollingModeOptions& o) {
  const std::size_t n = samples_per_window(t, o.window_s);
  const std::vector<Vec> m = window_means(w_body, n);
  const double cos_max = std::cos(o.max_angle_deg * kPi / 180);
  std::vector<RollingMode> modes;
  std::size_t i = 0;
  while (i < m.size()) {
    const double speed = norm(m[i]);
    if (speed <= o.min_speed_rad_s) {
      ++i;
      continue;
    }
    const Vec axis{m[i][0] / speed, m[i][1] / speed, m[i][2] / speed};
    double speed_sum = speed;
    std::size_t j = i;
    while (j + 1 < m.size()) {
      const double s = norm(m[j + 1]);
      if (s <= o.min_speed_rad_s || dot(m[j + 1], axis) / s < cos_max) break;
      speed_sum += s;
      ++j;
    }
    RollingMode mode;
    mode.start_s = t[i * n];
    mode.end_s = mode.start_s + static_cast<double>((j - i + 1) * n) * step_of(t);
    mode.axis = axis;
    mode.speed_rad_s = speed_sum / static_cast<double>(j - i + 1);
    if (mode.duration_s() >= o.min_hold_s) modes.push_back(mode);
    i = j + 1;
  }
  return modes;
}

int distinct_axes(const std::vector<RollingMode>& modes, double min_angle_deg) {
  const double cos_min = std::cos(min_angle_deg * kPi / 180);
  std::vector<Vec> axes;
  for (const auto& mode : modes) {
    const bool seen = std::any_of(axes.begin(), axes.end(), [&](const Vec& a) {
      return std::abs(dot(a, mode.axis)) > cos_min;
    });
    if (!seen) axes.push_back(mode.axis);
  }
  return static_cast<int>(axes.size());
}

int separate_modes(const std::vector<RollingMode>& modes, double min_gap_s, double min_angle_deg) {
  const double cos_min = std::cos(min_angle_deg * kPi / 180);
  int count = 0;
  const RollingMode* last = nullptr;
  for (const auto& mode : modes) {
    if (last == nullptr || mode.start_s - last->end_s >= min_gap_s ||
        std::abs(dot(mode.axis, last->axis)) < cos_min) {
      ++count;
    }
    last = &mode;
  }
  return count;
}

int speed_levels(const std::vector<RollingMode>& modes, double ratio) {
  std::vector<double> speeds;
  for (const auto& mode : modes) speeds.push_back(mode.speed_rad_s);
  std::sort(speeds.begin(), speeds.end());
  int levels = 0;
  double last = 0;
  for (double s : speeds) {
    if (levels == 0 || s > ratio * last) {
      ++levels;
      last = s;
    }
  }
  return levels;
}

double axis_fixity(const std::vector<Vec>& w_body, std::size_t from, std::size_t to,
                   double min_speed_rad_s) {
  Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
  std::size_t n = 0;
  for (std::size_t i = from; i < std::min(to, w_body.size()); ++i) {
    const Eigen::Vector3d w(w_body[i][0], w_body[i][1], w_body[i][2]);
    const double speed = w.norm();
    if (!(speed > min_speed_rad_s)) continue;
    moment += (w / speed) * (w / speed).transpose();
    ++n;
  }
  if (n == 0) return 0.0;
  moment /= static_cast<double>(n);
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(moment, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .maxCoeff();
}

std::vector<Stretch> resting_stretches(const std::vector<double>& t, const std::vector<Vec>& w,
                                       double window_s, double max_speed_rad_s, double min_hold_s) {
  const std::size_t n = samples_per_window(t, window_s);
  std::vector<double> speed;
  for (std::size_t k = 0; (k + 1) * n <= w.size(); ++k) {
    double s = 0;
    for (std::size_t i = k * n; i < (k + 1) * n; ++i) s += norm(w[i]);
    speed.push_back(s / static_cast<double>(n));
  }
  std::vector<Stretch> out;
  std::size_t i = 0;
  while (i < speed.size()) {
    if (speed[i] >= max_speed_rad_s) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < speed.size() && speed[j + 1] < max_speed_rad_s) ++j;
    const Stretch s{t[i * n], t[i * n] + static_cast<double>((j - i + 1) * n) * step_of(t)};
    if (s.duration_s() >= min_hold_s) out.push_back(s);
    i = j + 1;
  }
  return out;
}

}  // namespace hk::monitor
