#include "budget/error_measures.h"

#include <cmath>

#include <Eigen/SVD>

namespace isu {

ConeAngles cone_angles(const Mat3& a) {
  return {std::hypot(a(0, 1), a(0, 2)), std::hypot(a(1, 0), a(1, 2)), std::hypot(a(2, 0), a(2, 1))};
}

double total_rotation(const Mat3& a) {
  return std::sqrt(a(0, 1) * a(0, 1) + a(0, 2) * a(0, 2) + a(1, 2) * a(1, 2));
}

double exact_rotation_angle(const Mat3& T_true, const Mat3& T_computed) {
  Mat3 R = T_computed * T_true.transpose();
  // Orthonormalise (the polar factor) only where R is not a rotation already: the alignment
  // methods without a surveyed |g| build an orthonormal T, and for those the SVD, most of a
  // simulated trial's time, would change the angle only in the last bits (the polar factor of
  // R = Q (I + S) moves the angle by O(|S| angle); below 1e-13 that is round-off).
  if ((R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-13) {
    const Eigen::JacobiSVD<Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
    R = svd.matrixU() * svd.matrixV().transpose();
  }
  const Vec3 skew(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  return std::atan2(0.5 * skew.norm(), 0.5 * (R.trace() - 1.0));
}

double exact_cone_angle(const Mat3& T_true, const Mat3& T_computed, int axis) {
  const Vec3 a = T_true.row(axis).transpose(), b = T_computed.row(axis).transpose().normalized();
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace isu
