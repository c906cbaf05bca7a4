#include "budget/attitude_errors.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace isu {
namespace {

// North-east-down from up-east-north components (a proper rotation).
Mat3 ned_from_uen() {
  Mat3 P;
  P << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  return P;
}

// Each input's column of (dT·Tᵀ)_12, _13, _23 (PropagationInput::J rows 9 + 3i + j).
Eigen::Vector3d skew_elements(const PropagationInput& in) { return {in.J[9 + 1], in.J[9 + 2], in.J[9 + 5]}; }

}  // namespace

AttitudeAngles attitude_angles(const Mat3& T) {
  const Mat3 R = ned_from_uen() * T;  // body to north-east-down
  AttitudeAngles a;
  a.pitch = -std::asin(std::clamp(R(2, 0), -1.0, 1.0));
  a.heading = std::atan2(R(1, 0), R(0, 0));
  a.roll = std::atan2(R(2, 1), R(2, 2));
  return a;
}

std::optional<Eigen::Matrix3d> attitude_error_map(const Mat3& T) {
  const AttitudeAngles a = attitude_angles(T);
  if (std::abs(std::cos(a.pitch)) < 1e-6) return std::nullopt;
  const double cy = std::cos(a.heading), sy = std::sin(a.heading), cp = std::cos(a.pitch), sp = std::sin(a.pitch);
  Eigen::Matrix3d A;
  A.col(0) << cy * cp, sy * cp, -sp;  // Rz(ψ) Ry(θ) x: the roll axis
  A.col(1) << -sy, cy, 0.0;           // Rz(ψ) y: the pitch axis
  A.col(2) << 0.0, 0.0, 1.0;          // z: the heading axis (down)
  // φ_UEN from e = ((dT·Tᵀ)_12, _13, _23): [φ×] = dT·Tᵀ gives φ_U = -e_3, φ_E = e_2, φ_N = -e_1.
  Eigen::Matrix3d S;
  S << 0, 0, -1, 0, 1, 0, -1, 0, 0;
  return Eigen::Matrix3d(A.inverse() * ned_from_uen() * S);
}

AttitudeAngles attitude_one_sigma(const std::vector<PropagationInput>& inputs, const Eigen::MatrixXd& covariance, const Eigen::Matrix3d& map) {
  const int n = int(inputs.size());
  Eigen::MatrixXd G(3, n);
  for (int i = 0; i < n; ++i) G.col(i) = map * skew_elements(inputs[std::size_t(i)]);
  Eigen::Vector3d var;
  if (covariance.size() == 0) {
    Eigen::VectorXd s2(n);
    for (int i = 0; i < n; ++i) s2[i] = inputs[std::size_t(i)].size * inputs[std::size_t(i)].size;
    var = G.cwiseAbs2() * s2;
  } else {
    var = (G * covariance).cwiseProduct(G).rowwise().sum();
  }
  var = var.cwiseMax(0.0);
  return {std::sqrt(var[0]), std::sqrt(var[1]), std::sqrt(var[2])};
}

AttitudeAngles attitude_worst_case(const std::vector<PropagationInput>& inputs, const Eigen::Matrix3d& map) {
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& in : inputs) b += (map * skew_elements(in)).cwiseAbs() * in.size;
  return {b[0], b[1], b[2]};
}

}  // namespace isu
