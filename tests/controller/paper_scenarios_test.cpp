// SPDX-License-Identifier: Apache-2.0
// The paper's Sec. 3 on the plant it assumes there: a linear "two-wheeled robot" whose measured
// wheel velocities are x_{t+1} = alpha y_t + noise (alpha a hardware constant).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <Eigen/LU>

#include "hk/controller/homeokinetic_controller.hpp"
#include "time_loop_error.hpp"

using hk::controller::ControllerParams;
using hk::controller::HomeokineticController;

namespace {

constexpr double kAlpha = 1.0;
constexpr double kGamma = 1.5;  // gamma alpha > 1 (Sec. 3.1)
constexpr double kPi = 3.14159265358979323846;

const Eigen::Vector2d kP = Eigen::Vector2d(1.0, 1.0) / std::sqrt(2.0);  // Eq. 14
const Eigen::Vector2d kPPerp = Eigen::Vector2d(1.0, -1.0) / std::sqrt(2.0);

class LinearPlant {
 public:
  LinearPlant(int n, double noise, unsigned seed)
      : x_(Eigen::VectorXd::Zero(n)), noise_(noise), rng_(seed) {}
  const Eigen::VectorXd& sensors() const { return x_; }
  void act(const Eigen::VectorXd& y) {
    std::normal_distribution<double> normal(0.0, noise_);
    for (Eigen::Index i = 0; i < x_.size(); ++i) x_(i) = kAlpha * y(i) + normal(rng_);
  }

 private:
  Eigen::VectorXd x_;
  double noise_;
  std::mt19937 rng_;
};

double component(const Eigen::MatrixXd& M, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.dot(M * b);
}

// Runs the closed loop for `steps`; calls observe(t, controller, y) after each step.
template <typename Observe>
void run(HomeokineticController& controller, LinearPlant& plant, int steps, Observe&& observe) {
  Eigen::VectorXd y(controller.motors());
  for (int t = 0; t < steps; ++t) {
    REQUIRE(controller.step(plant.sensors(), y) == hk::controller::StepStatus::kOk);
    plant.act(y);
    observe(t, controller, y);
  }
}

ControllerParams deprivation_params() {
  ControllerParams p;
  p.eps_a = 0.05;
  p.damping = 0.001;
  p.a_init = 0.05;
  p.learn_controller = false;
  return p;
}

}  // namespace

TEST_CASE("DeprivedModelBecomesProjector", "[paper][deprivation]") {
  // Sec. 3.1: C = gamma p p^T fixed keeps every action in span(p); A learns alpha p p^T (Eq. 15).
  // As in Experiment I, h is modulated along p so that the robot drives forward and backward.
  HomeokineticController controller(2, 2, deprivation_params());
  controller.set_controller_matrix(kGamma * kP * kP.transpose());
  LinearPlant plant(2, 0.01, 1);
  plant.act(Eigen::Vector2d(0.3, 0.1));
  run(controller, plant, 3000, [](int t, HomeokineticController& c, const Eigen::VectorXd&) {
    c.set_controller_bias(0.8 * std::sin(2 * kPi * t / 200.0) * kP);
  });
  const Eigen::MatrixXd& A = controller.state().A;
  INFO("A =\n" << A);
  CHECK(component(A, kP, kP) == Approx(kAlpha).epsilon(0.05));
  CHECK(std::abs(component(A, kPPerp, kPPerp)) < 0.05);
  CHECK((A - kAlpha * kP * kP.transpose()).norm() < 0.1);
}

TEST_CASE("BootstrappingLearnsTheOrthogonalSubspace", "[paper][bootstrapping]") {
  // Sec. 3.2: from the deprived model, C = gamma p p^T + mu p_perp p_perp^T with small mu and
  // controller learning on, the p_perp p_perp^T part of C grows, then A learns p_perp: A -> alpha
  // I. The fluctuation that starts it (Eq. 16) is motor noise; no damping, so that A keeps what the
  // exploration taught it.
  ControllerParams p;
  p.eps_c = 0.05;
  p.eps_a = 0.1;
  p.clip_c = 0.01;
  p.noise = 0.05;
  p.seed = 2;
  HomeokineticController controller(2, 2, p);
  const double mu = 0.01;
  hk::controller::LearningState deprived = controller.state();
  deprived.A = kAlpha * kP * kP.transpose();
  deprived.C = kGamma * kP * kP.transpose() + mu * kPPerp * kPPerp.transpose();
  controller.restore(deprived);
  LinearPlant plant(2, 0.01, 2);
  plant.act(Eigen::Vector2d(0.3, 0.3));

  int c_grew_at = -1;
  int a_learnt_at = -1;
  double c_perp_max = 0;
  run(controller, plant, 6000, [&](int t, HomeokineticController& c, const Eigen::VectorXd&) {
    const double c_perp = component(c.state().C, kPPerp, kPPerp);
    const double a_perp = component(c.state().A, kPPerp, kPPerp);
    c_perp_max = std::max(c_perp_max, c_perp);
    if (c_grew_at < 0 && c_perp > 20 * mu) c_grew_at = t;
    if (a_learnt_at < 0 && a_perp > 0.5 * kAlpha) a_learnt_at = t;
  });
  const Eigen::MatrixXd& A = controller.state().A;
  INFO("C grew at " << c_grew_at << ", A learnt p_perp at " << a_learnt_at << ", max C_perp "
                    << c_perp_max << "\nA =\n"
                    << A << "\nC =\n"
                    << controller.state().C);
  REQUIRE(c_grew_at >= 0);
  REQUIRE(a_learnt_at >= 0);
  CHECK(c_grew_at < a_learnt_at);
  CHECK(component(A, kPPerp, kPPerp) == Approx(kAlpha).epsilon(0.1));
  CHECK((A - kAlpha * Eigen::Matrix2d::Identity()).norm() < 0.15);
}

TEST_CASE("ActivityEmergesFromDoNothingKnowNothing", "[paper][closed_loop]") {
  // Small C and A, a noisy linear plant: noise amplification sets in, the motors become active,
  // and E stays bounded and finite.
  ControllerParams p;
  p.c_init = 0.05;
  p.a_init = 0.05;
  p.init_random = 0.01;
  p.eps_c = 0.1;
  p.eps_a = 0.1;
  p.damping = 0.001;
  p.reg = 1e-3;
  p.clip_c = 0.01;
  p.clip_a = 0.1;
  p.seed = 3;
  HomeokineticController controller(3, 3, p);
  LinearPlant plant(3, 0.01, 3);
  double early_sq = 0, late_sq = 0, max_late_E = 0;
  bool finite = true;
  const int steps = 5000;
  run(controller, plant, steps, [&](int t, HomeokineticController& c, const Eigen::VectorXd& y) {
    finite = finite && y.allFinite() && std::isfinite(c.last_report().E) &&
             c.state().C.allFinite() && c.state().A.allFinite();
    if (t < 50) early_sq += y.squaredNorm() / 50;
    if (t >= steps - 1000) {
      late_sq += y.squaredNorm() / 1000;
      max_late_E = std::max(max_late_E, c.last_report().E);
    }
  });
  const double early_rms = std::sqrt(early_sq / 3), late_rms = std::sqrt(late_sq / 3);
  INFO("motor RMS early " << early_rms << ", late " << late_rms << ", max late E " << max_late_E
                          << "\nC =\n"
                          << controller.state().C << "\nA =\n"
                          << controller.state().A);
  CHECK(finite);
  CHECK(early_rms < 0.02);
  CHECK(late_rms > 0.3);
  CHECK(max_late_E < 10.0);
}

TEST_CASE("DeprivationComesFromTheDynamicsFromTheUnitMatrix", "[paper][deprivation]") {
  // Sec. 3.1 from A = I (a_init = 1), as Experiment I starts: with actions only along p, model
  // damping erodes A's gain along p_perp (nothing excites it), while learning keeps the p gain.
  ControllerParams p = deprivation_params();
  p.a_init = 1.0;
  p.damping = 0.0005;
  HomeokineticController controller(2, 2, p);
  controller.set_controller_matrix(kGamma * kP * kP.transpose());
  LinearPlant plant(2, 0.01, 4);
  plant.act(Eigen::Vector2d(0.3, 0.3));
  CHECK(component(controller.state().A, kPPerp, kPPerp) == Approx(1.0));
  double perp_at_2000 = 0;
  run(controller, plant, 4550, [&](int t, HomeokineticController& c, const Eigen::VectorXd&) {
    c.set_controller_bias(0.8 * std::sin(2 * kPi * t / 200.0) * kP);
    if (t == 2000) perp_at_2000 = component(c.state().A, kPPerp, kPPerp);
  });
  const double perp = component(controller.state().A, kPPerp, kPPerp);
  INFO("A =\n" << controller.state().A << "\nperp at 2000: " << perp_at_2000);
  CHECK(perp < 0.25);
  CHECK(perp < 0.5 * perp_at_2000);
  CHECK(component(controller.state().A, kP, kP) == Approx(kAlpha).epsilon(0.1));
}

TEST_CASE("TheDeprivedLoopErrorLivesInTheUnlearntSubspace", "[paper][bootstrapping]") {
  // Eq. 16-18 in the linear (small z) case: A = alpha p p^T, C = gamma p p^T + mu p_perp p_perp^T,
  // an action y = s p + sigma p_perp gives xi = alpha sigma p_perp (Eq. 17), and with the model
  // step dA = eps xi y^T, L = (A + dA) C. Then (L L^T)^-1 is (to leading order) the projector on
  // p_perp, and E = xi^T (L L^T)^-1 xi grows as 1 / mu^2 (Eq. 18): halving mu quadruples E.
  const double s = 0.5, sigma = 0.1, eps = 0.1, gamma = kGamma;
  const auto E_of = [&](double mu, double* perp_over_p) {
    const Eigen::Vector2d y = s * kP + sigma * kPPerp;
    const Eigen::Vector2d xi = kAlpha * sigma * kPPerp;
    const Eigen::Matrix2d A = kAlpha * kP * kP.transpose() + eps * xi * y.transpose();
    const Eigen::Matrix2d C = gamma * kP * kP.transpose() + mu * kPPerp * kPPerp.transpose();
    hk::controller::TimeLoopError tle(2, 2);
    // y = 0 for the loop's derivative: g' = 1, the linear case the paper treats.
    REQUIRE(tle.evaluate(C, A, Eigen::VectorXd::Zero(2), xi, 0.0));
    const Eigen::Matrix2d L = A * C;
    const Eigen::Matrix2d inverse = (L * L.transpose()).inverse();
    *perp_over_p = kPPerp.dot(inverse * kPPerp) / std::abs(kP.dot(inverse * kP));
    return tle.error();
  };
  double ratio_mu = 0, ratio_2mu = 0;
  const double mu = 0.01;
  const double e1 = E_of(mu, &ratio_mu), e2 = E_of(2 * mu, &ratio_2mu);
  INFO("E(mu) = " << e1 << ", E(2 mu) = " << e2
                  << ", Eq. 18: " << 1 / (2 * sigma * sigma * eps * eps * mu * mu)
                  << "; perp/p of (L L^T)^-1: " << ratio_mu << ", " << ratio_2mu);
  CHECK(ratio_mu >= 100);
  CHECK(ratio_2mu >= 100);
  CHECK(e1 / e2 == Approx(4.0).epsilon(0.1));
  // With unit p and p_perp (Eq. 14) the value is exactly 1 / (sigma^2 eps^2 mu^2) here; the paper
  // prints 1 / (2 sigma^2 eps^2 mu^2) (and 1 / 4 in the line before): a factor in its algebra.
  CHECK(e1 == Approx(1 / (sigma * sigma * eps * eps * mu * mu)).epsilon(1e-6));
}

TEST_CASE("TheLoopErrorIsBlindToTheSignOfTheOrthogonalGain", "[paper][bootstrapping]") {
  // Why Exp. I bootstraps into one of two behaviours (README, "Where the reproduction is
  // partial"): with C = gamma p p^T + mu p_perp p_perp^T, C(-mu) = C(mu) R for the reflection
  // R = I - 2 p_perp p_perp^T, so L L^T and E are the same for mu and -mu, and Eq. 11 grows |mu|
  // whichever sign the noise gave it. A negative mu makes the loop alternate at the control rate
  // (the wheels driven against each other on every step), a positive one turns the robot.
  const double s = 0.5, sigma = 0.1, eps = 0.1;
  const Eigen::Vector2d y0 = s * kP + sigma * kPPerp;
  const Eigen::Vector2d xi = kAlpha * sigma * kPPerp;
  const Eigen::MatrixXd A = kAlpha * kP * kP.transpose() + eps * xi * y0.transpose();
  const Eigen::VectorXd x = s * kP;  // the deprived state: sensors along p only
  const auto step = [&](double mu, double* E) {
    Eigen::MatrixXd C = kGamma * kP * kP.transpose() + mu * kPPerp * kPPerp.transpose();
    Eigen::VectorXd h = Eigen::VectorXd::Zero(2);
    const Eigen::VectorXd y = (C * x).array().tanh().matrix();
    hk::controller::TimeLoopError tle(2, 2);
    REQUIRE(tle.evaluate(C, A, y, xi, 0.0));
    *E = tle.error();
    const Eigen::MatrixXd before = C;
    REQUIRE(tle.apply_controller_step(x, y, 0.1, 0.0, C, h));
    return component(C - before, kPPerp, kPPerp) + component(C - before, kPPerp, kP);
  };
  for (double mu : {0.01, 0.1, 0.5}) {
    double e_plus = 0, e_minus = 0;
    const double d_plus = step(mu, &e_plus), d_minus = step(-mu, &e_minus);
    INFO("mu " << mu << ": E " << e_plus << " / " << e_minus << ", d(p_perp row) " << d_plus
               << " / " << d_minus);
    CHECK(e_plus == Approx(e_minus).epsilon(1e-9));
    CHECK(d_plus * mu > 0);  // |mu| grows, either way
    CHECK(d_minus * -mu > 0);
  }
}
