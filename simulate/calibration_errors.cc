#include "simulate/calibration_errors.h"

#include <Eigen/Eigenvalues>

#include "budget/component_estimate.h"

namespace isu {

Eigen::Matrix<double, 6, Eigen::Dynamic> component_error_jacobian(const InstrumentSpec& spec, const Mat3& T0,
                                                                  const Earth& earth) {
  const Vec3 a = T0.transpose() * earth.gravity_earth(), w = T0.transpose() * earth.earth_rate_earth();
  const TrueReadouts truth = true_readouts(spec, a, w);
  const Eigen::VectorXd zero_readout = Eigen::VectorXd::Zero(6);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, kCoefficientCount);
  Eigen::Matrix<double, 6, 1> scale;
  scale << Vec3::Constant(earth.gravity_m_s2), Vec3::Constant(earth.earth_rate_rad_s);
  for (int c = 0; c < kCoefficientCount; ++c) {
    const double h = std::max(1e-9, 1e-3 * spec.one_sigma[c]);
    Eigen::VectorXd plus = Eigen::VectorXd::Zero(kCoefficientCount), minus = plus;
    plus[c] = h;
    minus[c] = -h;
    const auto xp = component_errors_from_calibration<double>(spec, truth, a, w, earth, plus, zero_readout);
    const auto xm = component_errors_from_calibration<double>(spec, truth, a, w, earth, minus, zero_readout);
    J.col(c) = ((xp - xm) / (2.0 * h)).cwiseProduct(scale);
  }
  return J;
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
