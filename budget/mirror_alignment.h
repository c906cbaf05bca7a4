#pragma once
/// \file
/// Chart 3-1, mirror alignment, templated on the scalar. The source names it and leaves
/// it unanalysed for want of autocollimator data; isu implements it so the three
/// methods can be compared.
///
/// Two mirrors fixed to the ISU have unit normals M1, M2 (body components). Autocollimators
/// measure each normal's azimuth alpha_i and zenith angle theta_i; with the azimuth
/// convention of Chart 4-1 (a horizontal direction at azimuth a is sin(a) E - cos(a) N):
///   M_i(earth) = cos(theta_i) U + sin(theta_i) (sin(alpha_i) E - cos(alpha_i) N)
/// T follows from the two vector pairs by the TRIAD construction:
///   t1 = M1, t2 = (M1 x M2)/|M1 x M2|, t3 = t1 x t2 in both frames,  T = [t^E][t^B]^T.
#include <Eigen/Core>

namespace isu {

/// The unit normal of a mirror at `azimuth_rad` and `zenith_rad`, in earth components (U, E, N).
template <typename T>
Eigen::Matrix<T, 3, 1> mirror_normal_earth(const T& azimuth_rad, const T& zenith_rad) {
  using std::cos;
  using std::sin;
  return Eigen::Matrix<T, 3, 1>(cos(zenith_rad), sin(zenith_rad) * sin(azimuth_rad), -sin(zenith_rad) * cos(azimuth_rad));
}

/// The orthonormal frame of a and b: a, the unit part of b normal to a, and their cross product (rows).
template <typename T>
Eigen::Matrix<T, 3, 3> triad_frame(const Eigen::Matrix<T, 3, 1>& a, const Eigen::Matrix<T, 3, 1>& b) {
  using std::sqrt;
  const Eigen::Matrix<T, 3, 1> t1 = a / sqrt(a.squaredNorm());
  Eigen::Matrix<T, 3, 1> t2 = a.cross(b);
  t2 /= sqrt(t2.squaredNorm());
  Eigen::Matrix<T, 3, 3> m;
  m.col(0) = t1;
  m.col(1) = t2;
  m.col(2) = t1.cross(t2);
  return m;
}

/// The alignment T from the two mirrors' measured azimuths and zeniths and their body normals.
template <typename T>
Eigen::Matrix<T, 3, 3> mirror_alignment_matrix(const T& alpha1, const T& theta1, const T& alpha2, const T& theta2,
                                               const Eigen::Vector3d& mirror1_body, const Eigen::Vector3d& mirror2_body) {
  const Eigen::Matrix<T, 3, 3> earth = triad_frame(mirror_normal_earth(alpha1, theta1), mirror_normal_earth(alpha2, theta2));
  const Eigen::Matrix<T, 3, 3> body = triad_frame<T>(mirror1_body.cast<T>(), mirror2_body.cast<T>());
  return earth * body.transpose();
}

}  // namespace isu
