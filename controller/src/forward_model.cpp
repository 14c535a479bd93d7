#include "hk/controller/forward_model.hpp"

namespace hk::controller {

void model_error(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& y,
                 const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd& xi) {
  xi.noalias() = A * y;
  xi = x - b - xi;
}

void model_step(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& xi,
                const Eigen::VectorXd& y, double eps_a, double damping, Eigen::MatrixXd& dA,
                Eigen::VectorXd& db) {
  // Eq. 12
  for (Eigen::Index j = 0; j < dA.cols(); ++j) {
    dA.col(j) = (eps_a * y(j)) * xi - damping * A.col(j);
  }
  db = eps_a * xi - damping * b;
}

double model_flops(int sensors, int motors) {
  const double n = sensors;
  const double m = motors;
  return 2.0 * n * m + 2.0 * n    // xi
         + n + 3.0 * n * m        // dA
         + 3.0 * n;               // db
}

}  // namespace hk::controller
