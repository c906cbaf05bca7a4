#include "simulate/calibration_errors.h"

#include <Eigen/Eigenvalues>

#include "budget/sensitivity.h"

namespace isu {

Eigen::Matrix<double, 6, Eigen::Dynamic> component_error_jacobian(const InstrumentSpec& spec, const Mat3& T0,
                                                                  const Earth& earth) {
  // The exact first-order sensitivity of the budget engine (autodiff of the Chart 6-1
  // preprocessing), of the components normalised by g and Omega: scaled back to m/s^2 and rad/s.
  Eigen::Matrix<double, 6, 1> scale;
  scale << Vec3::Constant(earth.gravity_m_s2), Vec3::Constant(earth.earth_rate_rad_s);
  return scale.asDiagonal() * component_sensitivity(spec, T0, earth).J_x_dcoef;
}

Eigen::Matrix<double, 6, 6> component_error_covariance(const InstrumentSpec& spec, const Mat3& T0, const Earth& earth) {
  const auto J = component_error_jacobian(spec, T0, earth);
  return J * spec.coefficient_covariance() * J.transpose();
}

Eigen::Matrix<double, 6, 6> component_error_sqrt(const InstrumentSpec& spec, const Mat3& T0, const Earth& earth) {
  // Symmetric square root: works for a semidefinite covariance (zero one-sigmas).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(component_error_covariance(spec, T0, earth));
  return es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() * es.eigenvectors().transpose();
}

}  // namespace isu
