// SPDX-License-Identifier: Apache-2.0
#include "hk/controller/homeokinetic_controller.hpp"

#include <sstream>
#include <stdexcept>

#include "hk/controller/forward_model.hpp"
#include "kernels/matrix_vector.hpp"
#include "kernels/motor_tanh.hpp"
#include "time_loop_error.hpp"

namespace hk::controller {
namespace {

void add_uniform(Eigen::MatrixXd& M, double amplitude, std::mt19937_64& rng) {
  if (amplitude <= 0.0) return;
  std::uniform_real_distribution<double> uniform(-amplitude, amplitude);
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    for (Eigen::Index j = 0; j < M.cols(); ++j) M(i, j) += uniform(rng);
  }
}

void require_shape(const Eigen::MatrixXd& M, Eigen::Index rows, Eigen::Index cols,
                   const char* name) {
  if (M.rows() != rows || M.cols() != cols) {
    std::ostringstream s;
    s << name << " is " << M.rows() << " x " << M.cols() << ", expected " << rows << " x " << cols;
    throw std::invalid_argument(s.str());
  }
  if (!M.allFinite()) throw std::invalid_argument(std::string(name) + " has non-finite entries");
}

}  // namespace

struct HomeokineticController::StepWorkspace {
  StepWorkspace(int sensors, int motors) : time_loop_error(sensors, motors), tanh(motors) {}
  TimeLoopError time_loop_error;
  MotorTanh tanh;  // g of Eq. 2
};

HomeokineticController::HomeokineticController(int sensors, int motors,
                                               const ControllerParams& params)
    : params_(params),
      workspace_(
          std::make_unique<StepWorkspace>(sensors > 0 ? sensors : 1, motors > 0 ? motors : 1)),
      rng_(params.seed) {
  if (sensors < 1 || motors < 1) {
    throw std::invalid_argument("a controller needs at least one sensor and one motor, got n = " +
                                std::to_string(sensors) + ", m = " + std::to_string(motors));
  }
  initialise_state(sensors, motors);
  xi_ = Eigen::VectorXd::Zero(sensors);
  z_ = Eigen::VectorXd::Zero(motors);
}

HomeokineticController::~HomeokineticController() = default;
HomeokineticController::HomeokineticController(HomeokineticController&&) noexcept = default;
HomeokineticController& HomeokineticController::operator=(HomeokineticController&&) noexcept =
    default;

HomeokineticController::HomeokineticController(const HomeokineticController& other)
    : params_(other.params_),
      state_(other.state_),
      report_(other.report_),
      workspace_(std::make_unique<StepWorkspace>(*other.workspace_)),
      xi_(other.xi_),
      z_(other.z_),
      forget_previous_step_(other.forget_previous_step_),
      rng_(other.rng_),
      normal_(other.normal_) {}

HomeokineticController& HomeokineticController::operator=(const HomeokineticController& other) {
  if (this == &other) return *this;
  params_ = other.params_;
  state_ = other.state_;
  report_ = other.report_;
  *workspace_ = *other.workspace_;
  xi_ = other.xi_;
  z_ = other.z_;
  forget_previous_step_ = other.forget_previous_step_;
  rng_ = other.rng_;
  normal_ = other.normal_;
  return *this;
}

void HomeokineticController::initialise_state(int sensors, int motors) {
  rng_.seed(params_.seed);
  normal_.reset();
  state_.C = params_.c_init * Eigen::MatrixXd::Identity(motors, sensors);
  add_uniform(state_.C, params_.init_random, rng_);
  state_.A = params_.a_init * Eigen::MatrixXd::Identity(sensors, motors);
  add_uniform(state_.A, params_.init_random, rng_);
  state_.h = Eigen::VectorXd::Zero(motors);
  state_.b = Eigen::VectorXd::Zero(sensors);
  state_.x_prev = Eigen::VectorXd::Zero(sensors);
  state_.y_prev = Eigen::VectorXd::Zero(motors);
  state_.y_sent_prev = Eigen::VectorXd::Zero(motors);
  state_.step = 0;
}

StepStatus HomeokineticController::step(const Eigen::Ref<const Eigen::VectorXd>& x,
                                        Eigen::Ref<Eigen::VectorXd> y_sent) {
  if (x.size() != sensors() || y_sent.size() != motors() || !x.allFinite()) {
    return StepStatus::kRejectedInput;
  }
  report_ = StepReport{};
  if (state_.step > 0 && !forget_previous_step_) learn(x);
  forget_previous_step_ = false;

  // Eq. 1, 2
  multiply(state_.C, x, z_);
  z_ += state_.h;
  workspace_->tanh.apply(z_, state_.y_prev);
  y_sent = state_.y_prev;
  if (params_.noise > 0.0) {
    for (Eigen::Index i = 0; i < y_sent.size(); ++i) y_sent(i) += params_.noise * normal_(rng_);
  }
  y_sent = y_sent.cwiseMax(-1.0).cwiseMin(1.0);
  state_.y_sent_prev = y_sent;
  state_.x_prev = x;
  ++state_.step;
  return StepStatus::kOk;
}

void HomeokineticController::learn(const Eigen::Ref<const Eigen::VectorXd>& x) {
  LearningState& s = state_;
  model_error(s.A, s.b, s.y_sent_prev, x, xi_);
  report_.xi_norm = xi_.norm();

  const bool invertible =
      workspace_->time_loop_error.evaluate(s.C, s.A, s.y_prev, xi_, params_.reg);
  report_.E = workspace_->time_loop_error.error();
  report_.singular = !invertible;
  if (params_.learn_controller && invertible) {
    report_.learned_controller = workspace_->time_loop_error.apply_controller_step(
        s.x_prev, s.y_prev, params_.eps_c, params_.clip_c, s.C, s.h);
    report_.numerical_fault = !report_.learned_controller;
  }
  if (params_.learn_model) {
    report_.learned_model = apply_model_step(xi_, s.y_sent_prev, params_.eps_a, params_.damping,
                                             params_.clip_a, s.A, s.b);
    report_.numerical_fault = report_.numerical_fault || !report_.learned_model;
  }
}

SetResult HomeokineticController::set_parameter(std::string_view name, double value) {
  const ParameterPhase now = state_.step == 0 ? ParameterPhase::kStartUp : ParameterPhase::kRuntime;
  SetResult result = hk::controller::set_parameter(params_, name, value, now);
  const ParameterSpec* spec = find_parameter(name);
  if (result.applied() && spec->phase == ParameterPhase::kStartUp) {
    initialise_state(sensors(), motors());
  }
  return result;
}

void HomeokineticController::restore(const LearningState& state) {
  const Eigen::Index n = sensors();
  const Eigen::Index m = motors();
  require_shape(state.C, m, n, "C");
  require_shape(state.h, m, 1, "h");
  require_shape(state.A, n, m, "A");
  require_shape(state.b, n, 1, "b");
  require_shape(state.x_prev, n, 1, "x_prev");
  require_shape(state.y_prev, m, 1, "y_prev");
  require_shape(state.y_sent_prev, m, 1, "y_sent_prev");
  state_ = state;
}

void HomeokineticController::set_controller_matrix(const Eigen::MatrixXd& C) {
  require_shape(C, motors(), sensors(), "C");
  state_.C = C;
}

void HomeokineticController::set_controller_bias(const Eigen::VectorXd& h) {
  require_shape(h, motors(), 1, "h");
  state_.h = h;
}

void HomeokineticController::sent_instead(const Eigen::Ref<const Eigen::VectorXd>& y) {
  if (y.size() != motors()) {
    throw std::invalid_argument("sent motors: " + std::to_string(y.size()) + " entries, need " +
                                std::to_string(motors()));
  }
  if (!y.allFinite() || y.cwiseAbs().maxCoeff() > 1.0) {
    throw std::invalid_argument("sent motors: an entry is not finite or outside [-1, 1]");
  }
  state_.y_sent_prev = y;
}

namespace {
Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
checked_rows(const double* values, std::size_t count, Eigen::Index rows, Eigen::Index cols,
             const char* name) {
  if (count != static_cast<std::size_t>(rows * cols)) {
    throw std::invalid_argument(std::string(name) + " needs " + std::to_string(rows * cols) +
                                " values, got " + std::to_string(count));
  }
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> M(
      values, rows, cols);
  if (!M.allFinite()) throw std::invalid_argument(std::string(name) + " has non-finite entries");
  return M;
}
}  // namespace

void HomeokineticController::set_controller_matrix(const double* row_major, std::size_t count) {
  state_.C = checked_rows(row_major, count, motors(), sensors(), "C");
}

void HomeokineticController::set_controller_bias(const double* values, std::size_t count) {
  state_.h = checked_rows(values, count, motors(), 1, "h");
}

std::string HomeokineticController::random_state() const {
  std::ostringstream s;
  s << rng_ << ' ' << normal_;
  return s.str();
}

void HomeokineticController::set_random_state(const std::string& text) {
  std::istringstream s(text);
  std::mt19937_64 rng;
  std::normal_distribution<double> normal;
  s >> rng >> normal;
  if (s.fail()) throw std::invalid_argument("not a random generator state: '" + text + "'");
  rng_ = rng;
  normal_ = normal;
}

}  // namespace hk::controller
