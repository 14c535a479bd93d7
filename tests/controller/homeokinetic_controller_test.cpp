// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "controller/plain_reference_step.hpp"
#include "controller/test_matrices.hpp"
#include "hk/controller/homeokinetic_controller.hpp"

using hk::controller::ControllerParams;
using hk::controller::HomeokineticController;
using hk::controller::StepStatus;

TEST_CASE("StepMatchesThePlainReferenceStep", "[controller]") {
  ControllerParams p;
  p.eps_c = 0.2;
  p.eps_a = 0.15;
  p.damping = 0.003;
  p.reg = 0.01;
  p.clip_c = 0.02;
  p.clip_a = 0.05;
  p.init_random = 0.2;
  p.c_init = 0.8;
  p.seed = 11;
  const int n = GENERATE(2, 4);
  const int m = GENERATE(2, 3);
  HomeokineticController controller(n, m, p);
  hk::test::PlainReferenceStep reference(controller);
  std::mt19937_64 rng(99);
  Eigen::VectorXd y(m);
  for (int t = 0; t < 200; ++t) {
    const Eigen::VectorXd x = hk::test::uniform_vector(n, 1.0, rng);
    REQUIRE(controller.step(x, y) == StepStatus::kOk);
    const Eigen::VectorXd y_ref = reference.step(x, p);
    REQUIRE((y - y_ref).cwiseAbs().maxCoeff() < 1e-12);
    REQUIRE(controller.last_report().E == Approx(reference.E).epsilon(1e-9).margin(1e-14));
  }
  CHECK(hk::test::relative_max_error(controller.state().C, reference.C) < 1e-12);
  CHECK(hk::test::relative_max_error(controller.state().A, reference.A) < 1e-12);
}

TEST_CASE("InitialStateIsDoNothingKnowNothingPlusSeededNoise", "[controller]") {
  ControllerParams p;
  p.c_init = 0.1;
  p.a_init = 0.2;
  p.init_random = 0.01;
  p.seed = 5;
  const HomeokineticController a(3, 2, p), b(3, 2, p);
  CHECK(a.state().C == b.state().C);
  CHECK(a.state().A == b.state().A);
  CHECK((a.state().C - 0.1 * Eigen::MatrixXd::Identity(2, 3)).cwiseAbs().maxCoeff() <= 0.01);
  CHECK((a.state().A - 0.2 * Eigen::MatrixXd::Identity(3, 2)).cwiseAbs().maxCoeff() <= 0.01);
  CHECK(a.state().C != 0.1 * Eigen::MatrixXd::Identity(2, 3));
  CHECK(a.state().h.isZero(0.0));
  CHECK(a.state().b.isZero(0.0));
  p.seed = 6;
  const HomeokineticController c(3, 2, p);
  CHECK(c.state().C != a.state().C);
}

TEST_CASE("FirstStepOnlyActs", "[controller]") {
  HomeokineticController controller(2, 2);
  const Eigen::MatrixXd C0 = controller.state().C;
  Eigen::VectorXd y(2);
  REQUIRE(controller.step(Eigen::Vector2d(0.3, -0.2), y) == StepStatus::kOk);
  CHECK(controller.state().C == C0);
  CHECK(controller.last_report().E == 0.0);
  CHECK(y(0) == Approx(std::tanh(0.3)));
  CHECK(y(1) == Approx(std::tanh(-0.2)));
}

TEST_CASE("LearningSwitchesHoldTheirMatrices", "[controller]") {
  ControllerParams p;
  p.learn_controller = false;
  HomeokineticController controller(2, 2, p);
  const Eigen::MatrixXd C0 = controller.state().C;
  const Eigen::MatrixXd A0 = controller.state().A;
  Eigen::VectorXd y(2);
  controller.step(Eigen::Vector2d(0.3, -0.2), y);
  controller.step(Eigen::Vector2d(0.1, 0.4), y);
  CHECK(controller.state().C == C0);
  CHECK(controller.state().A != A0);
  CHECK(controller.last_report().E > 0.0);  // E is still evaluated for monitoring
  REQUIRE(controller.set_parameter("learn_controller", 1).applied());
  REQUIRE(controller.set_parameter("learn_model", 0).applied());
  const Eigen::MatrixXd A1 = controller.state().A;
  controller.step(Eigen::Vector2d(-0.2, 0.3), y);
  CHECK(controller.state().C != C0);
  CHECK(controller.state().A == A1);
}

TEST_CASE("MotorsSentInsteadAreWhatTheModelLearnsFrom", "[controller]") {
  // Open-loop replay: the model error of the next step is x - (A y_replayed + b) (Eq. 12).
  ControllerParams p;
  p.learn_controller = false;
  p.init_random = 0.1;
  p.seed = 3;
  p.eps_a = 0.1;
  p.damping = 0.002;
  p.clip_a = 0.0;  // no clip
  HomeokineticController controller(3, 2, p);
  Eigen::VectorXd y(2);
  controller.step(Eigen::Vector3d(0.3, -0.2, 0.1), y);
  const Eigen::Vector2d replayed(0.9, -0.7);
  REQUIRE((replayed - y).cwiseAbs().maxCoeff() > 0.5);
  controller.sent_instead(replayed);
  CHECK(controller.state().y_sent_prev == replayed);
  const Eigen::MatrixXd A = controller.state().A;
  const Eigen::VectorXd b = controller.state().b;
  const Eigen::Vector3d x(0.2, 0.5, -0.4);
  controller.step(x, y);
  CHECK(controller.last_report().xi_norm == Approx((x - (A * replayed + b)).norm()));
  // Eq. 12 from the replayed motors: dA = eps_a xi y^T - damping A (unclipped here).
  const Eigen::VectorXd xi = x - (A * replayed + b);
  const Eigen::MatrixXd expected = A + p.eps_a * xi * replayed.transpose() - p.damping * A;
  CHECK(hk::test::relative_max_error(controller.state().A, expected) < 1e-9);
  // What a step cannot send is refused.
  CHECK_THROWS_AS(controller.sent_instead(Eigen::Vector3d(0, 0, 0)), std::invalid_argument);
  CHECK_THROWS_AS(controller.sent_instead(Eigen::Vector2d(1.5, 0)), std::invalid_argument);
  CHECK_THROWS_AS(controller.sent_instead(Eigen::Vector2d(std::nan(""), 0)), std::invalid_argument);
}

TEST_CASE("ClippingBoundsEveryUpdateElement", "[controller]") {
  ControllerParams p;
  p.eps_c = 5.0;
  p.eps_a = 5.0;
  p.clip_c = 0.001;
  p.clip_a = 0.002;
  HomeokineticController controller(3, 3, p);
  std::mt19937_64 rng(2);
  Eigen::VectorXd y(3);
  bool some_update_was_clipped = false;
  for (int t = 0; t < 20; ++t) {
    const hk::controller::LearningState before = controller.state();
    controller.step(hk::test::uniform_vector(3, 1.0, rng), y);
    const auto& after = controller.state();
    const double dC = (after.C - before.C).cwiseAbs().maxCoeff();
    const double dh = (after.h - before.h).cwiseAbs().maxCoeff();
    const double dA = (after.A - before.A).cwiseAbs().maxCoeff();
    const double db = (after.b - before.b).cwiseAbs().maxCoeff();
    REQUIRE(dC <= 0.001 + 1e-15);
    REQUIRE(dh <= 0.001 + 1e-15);
    REQUIRE(dA <= 0.002 + 1e-15);
    REQUIRE(db <= 0.002 + 1e-15);
    if (dC == Approx(0.001) && dA == Approx(0.002)) some_update_was_clipped = true;
  }
  CHECK(some_update_was_clipped);
}

TEST_CASE("BadSensorVectorsAreRejectedAndChangeNothing", "[controller]") {
  HomeokineticController controller(2, 2);
  Eigen::VectorXd y = Eigen::VectorXd::Constant(2, 0.5);
  controller.step(Eigen::Vector2d(0.1, 0.2), y);
  const hk::controller::LearningState before = controller.state();
  const Eigen::VectorXd y_before = y;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(controller.step(Eigen::Vector2d(nan, 0.2), y) == StepStatus::kRejectedInput);
  CHECK(controller.step(Eigen::Vector2d(0.1, -inf), y) == StepStatus::kRejectedInput);
  CHECK(controller.step(Eigen::Vector3d(0.1, 0.2, 0.3), y) == StepStatus::kRejectedInput);
  CHECK(controller.state().C == before.C);
  CHECK(controller.state().A == before.A);
  CHECK(controller.state().step == before.step);
  CHECK(y == y_before);
}

TEST_CASE("MotorNoiseIsSeededAndClamped", "[controller]") {
  ControllerParams p;
  p.noise = 0.5;
  p.c_init = 3.0;  // drives tanh near +-1 so that the clamp matters
  p.seed = 21;
  HomeokineticController a(2, 2, p), b(2, 2, p);
  p.seed = 22;
  HomeokineticController c(2, 2, p);
  Eigen::VectorXd ya(2), yb(2), yc(2);
  bool differs = false;
  for (int t = 0; t < 50; ++t) {
    const Eigen::Vector2d x(std::sin(0.3 * t), std::cos(0.2 * t));
    a.step(x, ya);
    b.step(x, yb);
    c.step(x, yc);
    REQUIRE(ya == yb);
    REQUIRE(ya.cwiseAbs().maxCoeff() <= 1.0);
    differs = differs || ya != yc;
  }
  CHECK(differs);
}

TEST_CASE("ControllerMatrixAndBiasCanBeSetWithTheirShapes", "[controller]") {
  HomeokineticController controller(3, 2);
  Eigen::MatrixXd C = Eigen::MatrixXd::Constant(2, 3, 0.6);
  controller.set_controller_matrix(C);
  CHECK(controller.state().C == C);
  CHECK_THROWS_WITH(controller.set_controller_matrix(Eigen::MatrixXd::Zero(3, 2)),
                    Catch::Contains("expected 2 x 3"));
  controller.set_controller_bias(Eigen::Vector2d(0.1, -0.1));
  CHECK(controller.state().h == Eigen::Vector2d(0.1, -0.1));
  Eigen::VectorXd bad(2);
  bad << 0.0, std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(controller.set_controller_bias(bad), Catch::Contains("non-finite"));
  CHECK_THROWS(HomeokineticController(0, 2));
}

TEST_CASE("StartUpParametersAreFixedOnceStepping", "[controller]") {
  HomeokineticController controller(2, 2);
  CHECK(controller.set_parameter("c_init", 0.5).applied());
  CHECK(controller.state().C == 0.5 * Eigen::MatrixXd::Identity(2, 2));  // re-initialised
  CHECK(controller.set_parameter("init_random", 0.1).applied());
  ControllerParams same;
  same.c_init = 0.5;
  same.init_random = 0.1;
  CHECK(controller.state().C == HomeokineticController(2, 2, same).state().C);
  Eigen::VectorXd y(2);
  controller.step(Eigen::Vector2d(0.1, 0.2), y);
  CHECK(controller.set_parameter("init_random", 0.2).outcome ==
        hk::controller::ParameterOutcome::kNotAtRuntime);
  CHECK(controller.set_parameter("eps_c", 0.2).applied());
  CHECK(controller.params().eps_c == 0.2);
}
