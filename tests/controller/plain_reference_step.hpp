// SPDX-License-Identifier: Apache-2.0
#pragma once
// The reference step of docs/design.md written in the plainest dynamic-size Eigen, one expression
// per line, with temporaries everywhere and noise-free. Two uses: the independent reference that
// HomeokineticController is tested against, and the "straightforward implementation" baseline
// of deploy/bench.sh.

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "hk/controller/homeokinetic_controller.hpp"

namespace hk::test {

struct PlainReferenceStep {
  Eigen::MatrixXd C, A;
  Eigen::VectorXd h, b, x_prev, y_prev;
  long t = 0;
  double E = 0.0;

  explicit PlainReferenceStep(const hk::controller::HomeokineticController& c)
      : C(c.state().C), A(c.state().A), h(c.state().h), b(c.state().b) {}

  static Eigen::MatrixXd clipped(const Eigen::MatrixXd& d, double bound) {
    return bound > 0 ? Eigen::MatrixXd(d.cwiseMax(-bound).cwiseMin(bound)) : d;
  }

  Eigen::VectorXd step(const Eigen::VectorXd& x, const hk::controller::ControllerParams& p) {
    E = 0.0;
    if (t > 0) {
      const Eigen::VectorXd xi = x - (A * y_prev + b);
      const Eigen::VectorXd gp = 1.0 - y_prev.array().square();
      const Eigen::MatrixXd L = A * gp.asDiagonal() * C;
      const Eigen::MatrixXd Q =
          L * L.transpose() + p.reg * Eigen::MatrixXd::Identity(L.rows(), L.rows());
      const Eigen::VectorXd u = Q.llt().solve(xi);
      const Eigen::VectorXd v = L.transpose() * u;
      E = xi.dot(u);
      const Eigen::VectorXd mu = A.transpose() * u;
      const Eigen::VectorXd zeta = gp.cwiseProduct(mu);
      const Eigen::VectorXd rho = C * v;
      const Eigen::VectorXd k = zeta.cwiseProduct(rho).cwiseProduct(y_prev);
      const Eigen::MatrixXd dC = p.eps_c * (zeta * v.transpose() - 2 * k * x_prev.transpose());
      const Eigen::MatrixXd dh = -2 * p.eps_c * k;
      const Eigen::MatrixXd dA = p.eps_a * xi * y_prev.transpose() - p.damping * A;
      const Eigen::MatrixXd db = p.eps_a * xi - p.damping * b;
      if (p.learn_controller) {
        C += clipped(dC, p.clip_c);
        h += clipped(dh, p.clip_c);
      }
      if (p.learn_model) {
        A += clipped(dA, p.clip_a);
        b += clipped(db, p.clip_a);
      }
    }
    y_prev = (C * x + h).array().tanh();
    x_prev = x;
    ++t;
    return y_prev;
  }
};

}  // namespace hk::test
