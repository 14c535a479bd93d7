// SPDX-License-Identifier: Apache-2.0
#pragma once
// The homeokinetic controller of Der, Hesse and Martius (2006): a one-layer controller
// y = tanh(C x + h) (Eq. 1, 2) and a linear forward model x' = A y + b (Eq. 3, 12) that learn
// together by descending the time-loop error E (Eq. 8, 11). One call of step() is the reference
// step of docs/design.md:
//
//   t > 0:  xi = x - (A y_sent_prev + b)
//           [learn_controller] dC, dh from Eq. 11 at (C, h, A, x_prev, y_prev), clipped to +-clip_c
//           [learn_model]      dA, db from Eq. 12 at (A, b, xi, y_sent_prev), clipped to +-clip_a
//           then C += dC, h += dh, A += dA, b += db (every update from the values before any)
//   always: y = tanh(C x + h), y_sent = clamp(y + noise N(0, 1), -1, 1)
//
// Initial state: C = c_init I + U(-r, r), A = a_init I + U(-r, r) (r = init_random; C drawn
// first, row by row, then A), h = b = 0. Random draws come from one mt19937_64 seeded with
// `seed`; a noise draw happens only on steps with noise > 0.

#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include <Eigen/Core>

#include "hk/controller/parameter_table.hpp"

namespace hk::controller {

// Everything that is learnt or remembered between steps (the "state" beside the parameters).
struct LearningState {
  Eigen::MatrixXd C;            // m x n
  Eigen::VectorXd h;            // m
  Eigen::MatrixXd A;            // n x m
  Eigen::VectorXd b;            // n
  Eigen::VectorXd x_prev;       // n, sensor vector of the previous step
  Eigen::VectorXd y_prev;       // m, tanh(z) of the previous step, before noise
  Eigen::VectorXd y_sent_prev;  // m, the motor vector sent at the previous step
  std::uint64_t step = 0;       // steps taken so far (t of the next step)
};

// What one step did.
struct StepReport {
  double E = 0.0;                   // time-loop error (Eq. 8); 0 at t = 0, +inf when singular
  double xi_norm = 0.0;             // |xi|, the model error
  bool learned_controller = false;  // C and h were changed
  bool learned_model = false;       // A and b were changed
  bool singular = false;            // L L^T + reg I was not positive definite: C, h kept
  bool numerical_fault = false;     // an update was not finite and was dropped
};

enum class StepStatus {
  kOk,
  kRejectedInput,  // x had the wrong length or a non-finite entry: nothing changed
};

class HomeokineticController {
 public:
  // Preallocates everything for n sensors and m motors (1 <= n, m). Throws std::invalid_argument
  // for sizes < 1. The parameters are taken as given (they come from the table's set_parameter).
  HomeokineticController(int sensors, int motors, const ControllerParams& params = {});
  ~HomeokineticController();
  HomeokineticController(HomeokineticController&&) noexcept;
  HomeokineticController& operator=(HomeokineticController&&) noexcept;
  HomeokineticController(const HomeokineticController& other);
  // Between controllers of the same n and m, copies without allocating (CheckpointWriter).
  HomeokineticController& operator=(const HomeokineticController& other);

  // One reference step. Writes y_sent (m entries). Real-time safe: no allocation, no throw.
  StepStatus step(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y_sent);

  const StepReport& last_report() const { return report_; }
  const LearningState& state() const { return state_; }
  const ControllerParams& params() const { return params_; }
  int sensors() const { return static_cast<int>(state_.A.rows()); }
  int motors() const { return static_cast<int>(state_.C.rows()); }

  // Changes one parameter. Start-up parameters (c_init, a_init, init_random, seed) are accepted
  // only before the first step and re-initialise C, h, A, b and the random generator from the
  // parameters (so a C set before them is replaced). Not real-time safe.
  SetResult set_parameter(std::string_view name, double value);

  // Replaces the learnt state (e.g. from a checkpoint). Throws std::invalid_argument when a
  // shape differs from this controller's n, m or a value is not finite.
  void restore(const LearningState& state);
  // Sets C (m x n) or h (m) directly (Experiment I fixes C and modulates h). Throws
  // std::invalid_argument on a wrong shape or a non-finite value.
  void set_controller_matrix(const Eigen::MatrixXd& C);
  void set_controller_bias(const Eigen::VectorXd& h);
  // The same from `count` values as they come on the wire: C row-major (m * n values), h (m).
  // Real-time safe. Throws std::invalid_argument for another count or a non-finite value.
  void set_controller_matrix(const double* row_major, std::size_t count);
  void set_controller_bias(const double* values, std::size_t count);

  // The plant was sent `y` instead of the y_sent of the last step() (an open-loop replay: the
  // snakes' babbling control): the next step's model error xi and model learning (Eq. 12) use y.
  // Controller learning (Eq. 11) still uses the step's own tanh(C x + h), so this is meant for
  // learn_controller off. Real-time safe. Throws std::invalid_argument when y has not m entries,
  // or an entry is not finite or outside [-1, 1] (what a step can send).
  void sent_instead(const Eigen::Ref<const Eigen::VectorXd>& y);

  // The next step acts without learning: its sensor vector does not follow from the previous
  // step's motors (the plant restarted, or sensors came back after a gap). C, h, A, b are kept.
  void forget_previous_step() { forget_previous_step_ = true; }

  // The random generator's state as text, to resume a noise sequence exactly after a restart.
  std::string random_state() const;
  // Throws std::invalid_argument when the text is not a state written by random_state().
  void set_random_state(const std::string& text);

 private:
  void initialise_state(int sensors, int motors);
  void learn(const Eigen::Ref<const Eigen::VectorXd>& x);

  ControllerParams params_;
  LearningState state_;
  StepReport report_;
  // The time-loop error (Eq. 8, 11) and g of Eq. 2 with their buffers, on the small-matrix
  // kernels of controller/src/kernels/ (private to hk_controller).
  struct StepWorkspace;
  std::unique_ptr<StepWorkspace> workspace_;
  Eigen::VectorXd xi_;  // n
  Eigen::VectorXd z_;   // m
  bool forget_previous_step_ = false;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
};

}  // namespace hk::controller
