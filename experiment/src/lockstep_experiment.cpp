// SPDX-License-Identifier: Apache-2.0
#include "hk/experiment/lockstep_experiment.hpp"

#include <cmath>
#include <string>

namespace hk::experiment {

using hk::controller::ParameterOutcome;

LockstepExperiment::LockstepExperiment(const ExperimentConfig& config)
    : config_(config),
      plant_(config.plant),
      monitor_(config.out, config.robot, plant_.sensors(), plant_.motors(), config.analysis,
               config.max_hz),
      x_(plant_.sensors()),
      y_(plant_.motors()) {
  if (config_.replay.size() > 0) {
    if (config_.replay.cols() != plant_.motors() ||
        config_.replay_offset.size() != static_cast<std::size_t>(plant_.motors())) {
      throw std::invalid_argument("replay: " + std::to_string(config_.replay.cols()) +
                                  " motors and " + std::to_string(config_.replay_offset.size()) +
                                  " offsets for a plant of " + std::to_string(plant_.motors()));
    }
    if (!config_.replay.allFinite() || config_.replay.cwiseAbs().maxCoeff() > 1.0) {
      throw std::invalid_argument("replay: a motor value is not finite or outside [-1, 1]");
    }
    if (config_.controller.learn_controller) {
      throw std::invalid_argument(
          "replay: controller learning is on (a replay is the babbling control: --control off)");
    }
  }
  statuses_.reserve(hk::controller::ParameterRequests::kMaxStatusesPerCall);
  for (const auto& request : config_.schedule) {
    statuses_.clear();
    requests_.handle(nullptr, request, statuses_);
    check(statuses_);
  }
}

LockstepExperiment::~LockstepExperiment() = default;

std::vector<std::size_t> spread_offsets(std::size_t rows, int motors) {
  std::vector<std::size_t> offsets;
  for (int j = 0; j < motors; ++j) {
    offsets.push_back(rows * static_cast<std::size_t>(j) / static_cast<std::size_t>(motors));
  }
  return offsets;
}

void LockstepExperiment::check(const std::vector<hk::controller::RequestStatus>& statuses) const {
  for (const auto& s : statuses) {
    if (s.result != ParameterOutcome::kApplied && s.result != ParameterOutcome::kScheduled) {
      throw ScheduleRefused("schedule request " + std::to_string(s.id) + " (" + s.name.str() +
                            ") refused at step " + std::to_string(s.step) + ": " + s.reason.str());
    }
  }
}

void LockstepExperiment::start_controller() {
  const int n = plant_.sensors(), m = plant_.motors();
  controller_ = std::make_unique<hk::controller::HomeokineticController>(n, m, config_.controller);
  requests_.reserve_values(static_cast<std::size_t>(n * m));
  a_.resize(static_cast<std::size_t>(n * m));
  c_.resize(static_cast<std::size_t>(n * m));
  statuses_.clear();
  requests_.release_held(*controller_, statuses_);
  check(statuses_);
}

// What hk-controller's hk/state sample carries and hk-monitor records (controller_telemetry.cpp).
void LockstepExperiment::post_state(std::uint64_t step, std::uint64_t seq) {
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const auto& s = controller_->state();
  const auto& r = controller_->last_report();
  Eigen::Map<RowMajor>(a_.data(), s.A.rows(), s.A.cols()) = s.A;
  Eigen::Map<RowMajor>(c_.data(), s.C.rows(), s.C.cols()) = s.C;
  hk::monitor::StateRecord record;
  record.step = step;
  record.seq = seq;
  record.E = std::isfinite(r.E) ? r.E : -1.0;
  record.xi_norm = r.xi_norm;
  record.A = a_.data();
  record.C = c_.data();
  record.h = s.h.data();
  record.b = s.b.data();
  record.learn_controller = controller_->params().learn_controller;
  record.learn_model = controller_->params().learn_model;
  record.frozen = false;
  monitor_.state(record, controller_->sensors(), controller_->motors());
}

void LockstepExperiment::step() {
  const std::uint64_t seq = frames_;
  plant_.sense(x_.data());
  const double t = plant_.time_s();
  monitor_.sensors(seq, t, x_.data(), plant_.sensors());

  if (!controller_) start_controller();
  statuses_.clear();
  requests_.apply_due(*controller_, statuses_);
  check(statuses_);
  controller_->step(x_, y_);
  if (config_.replay.size() > 0) {
    const auto rows = static_cast<std::size_t>(config_.replay.rows());
    for (Eigen::Index j = 0; j < y_.size(); ++j) {
      const std::size_t offset = config_.replay_offset[static_cast<std::size_t>(j)];
      y_(j) = config_.replay(static_cast<Eigen::Index>((seq + offset) % rows), j);
    }
    controller_->sent_instead(y_);
  }
  const std::uint64_t step = controller_->state().step - 1;
  monitor_.motors(seq, y_.data(), plant_.motors());
  if (config_.state_every > 0 && step % config_.state_every == 0) post_state(step, seq);

  plant_.set_motors(y_.data(), static_cast<std::size_t>(y_.size()));
  const hk::plant::Pose p = plant_.pose();
  hk::monitor::PoseRecord record;
  record.seq = seq;
  record.t = t;
  record.position = p.position_m.data();
  record.orientation = p.orientation.data();
  record.velocity = p.linear_velocity_m_s.data();
  record.angular_velocity = p.angular_velocity_rad_s.data();
  monitor_.pose(record);
  for (int i = 0; i < config_.control_interval; ++i) plant_.step();
  ++frames_;
}

void LockstepExperiment::run() {
  while (!done()) step();
  monitor_.flush();
}

}  // namespace hk::experiment
