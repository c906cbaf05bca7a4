#include "navigate/van_loan.h"

#include <unsupported/Eigen/MatrixFunctions>

namespace isu {

DiscreteStep van_loan_step(const Eigen::MatrixXd& F, const Eigen::MatrixXd& Qc, double dt_s) {
  const Eigen::Index n = F.rows();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  M.topLeftCorner(n, n) = -F * dt_s;
  M.topRightCorner(n, n) = Qc * dt_s;
  M.bottomRightCorner(n, n) = F.transpose() * dt_s;
  const Eigen::MatrixXd E = M.exp();
  DiscreteStep s;
  s.Phi = E.bottomRightCorner(n, n).transpose();
  s.Qd = s.Phi * E.topRightCorner(n, n);
  s.Qd = 0.5 * (s.Qd + s.Qd.transpose()).eval();  // symmetric to rounding
  return s;
}

}  // namespace isu
