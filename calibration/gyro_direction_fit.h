#pragma once
// The table-less calibration's gyro fit (tableless_calibration.h): the 9 parameters of T_g K_g that
// make the rotation integrated over each motion carry the gravity direction measured before it into
// the one measured after, minimise sum_k |u_after,k - R_k^T u_before,k|^2.
//
// By Levenberg-Marquardt on the preintegrated rotations (rotation_preintegration.h): one pass over the
// samples gives each motion's R_k and its Jacobian; the fit then iterates on R_k Exp(H_k dp) without
// touching the samples, and passes again from the new parameters, until a pass moves them no more.
#include <array>
#include <vector>

#include "calibration/rotation_preintegration.h"
#include "imu_log/imu_log.h"

namespace isu {

struct DirectionMotion {
  std::size_t b = 0, e = 0;  // integrated from sample b to sample e
  Eigen::Vector3d u_before = Eigen::Vector3d::UnitZ(), u_after = Eigen::Vector3d::UnitZ();
};

struct GyroDirectionFit {
  std::array<double, 9> p{};
  std::vector<PreintegratedRotation> rotations;  // at p, with Jacobians
  double ssr = 0.0;                              // sum of squared residuals at p
  int passes = 0, iterations = 0;
};

// The residual of one motion and its Jacobian in the 9 parameters, from its preintegrated rotation.
Eigen::Vector3d direction_residual(const DirectionMotion& m, const PreintegratedRotation& r);
Eigen::Matrix<double, 3, 9> direction_jacobian(const DirectionMotion& m, const PreintegratedRotation& r);
Eigen::Matrix3d direction_bias_jacobian(const DirectionMotion& m, const PreintegratedRotation& r);

// The sum of squared residuals at p (a pass without Jacobians).
double direction_ssr(const ImuLog& log, const std::vector<DirectionMotion>& motions, const Eigen::Vector3d& bias, const std::array<double, 9>& p);

// From `start`, with the parameters `held` fixed at their start values.
GyroDirectionFit fit_gyro_directions(const ImuLog& log, const std::vector<DirectionMotion>& motions, const Eigen::Vector3d& bias,
                                     const std::array<double, 9>& start, int max_iterations, const std::array<bool, 9>& held = {});

// Holds parameters in a Levenberg-Marquardt step of 9 (the accelerometers' fit and the gyros'): their
// rows and columns of the normal equations A become the identity's and their gradient g zero, so that
// their step is zero and the others' is that of the reduced problem.
void hold_in_normal_equations(Eigen::Matrix<double, 9, 9>& A, Eigen::Matrix<double, 9, 1>& g, const std::array<bool, 9>& held);

}  // namespace isu
