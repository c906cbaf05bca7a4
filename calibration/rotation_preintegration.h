#pragma once
// The rotation a gyro triad integrates over a stretch of a raw log, with its first-order change in the
// triad's 9 parameters and its bias: on-manifold preintegration (Forster, Carlone, Dellaert and
// Scaramuzza, "On-manifold preintegration for real-time visual-inertial odometry", IEEE T-RO 2017),
// so that a fit need not integrate every sample at every iteration (docs/lab-data.md).
//
// The calibrated rate is w = T_g K_g (raw - b) (tableless_calibration.h, parameters g_yz, g_zy, g_xz,
// g_zx, g_xy, g_yx, k_x, k_y, k_z). Between samples i and i+1 (step h, negative backwards in time) the
// rate is taken as linear, whose rotation to third order is Exp(phi), phi = (w_i + w_{i+1}) h / 2 +
// (h^2 / 12) w_i x w_{i+1} (the coning term). R = Exp(phi_0) ... Exp(phi_{n-1}) maps vectors of the
// body at the last sample into the body at the first. A change dp, db of the parameters changes it to
// R Exp(d_params dp + d_bias db) to first order, with
//   d_params = sum_s C_s^T J_r(phi_s) d phi_s / dp,   C_s = Exp(phi_{s+1}) ... Exp(phi_{n-1}),
// J_r the right Jacobian of SO(3); the coning term's own derivative (order h^2) is left out.
#include <cstddef>

#include <Eigen/Core>

#include "imu_log/imu_log.h"

namespace isu {

Eigen::Matrix3d so3_exp(const Eigen::Vector3d& phi);
Eigen::Vector3d so3_log(const Eigen::Matrix3d& R);
Eigen::Matrix3d so3_right_jacobian(const Eigen::Vector3d& phi);
Eigen::Matrix3d skew3(const Eigen::Vector3d& v);

// T_g K_g of the 9 parameters.
Eigen::Matrix3d gyro_triad_matrix(const double* p);

struct PreintegratedRotation {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 3, 9> d_params = Eigen::Matrix<double, 3, 9>::Zero();
  Eigen::Matrix3d d_bias = Eigen::Matrix3d::Zero();
};

// From sample b to sample e of `log` (e < b: backwards in time), with the raw gyro bias `bias`.
// Without `jacobians` only R is formed.
PreintegratedRotation preintegrate_rotation(const double* p, const ImuLog& log, std::size_t b, std::size_t e, const Eigen::Vector3d& bias,
                                            bool jacobians = true);

}  // namespace isu
