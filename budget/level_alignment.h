#pragma once
/// \file
/// Chart 4-1, level alignment, templated on the scalar (double or ceres::Jet).
///
/// Inputs: the measured specific force g_body (body components, m/s^2) and the mirror
/// azimuth alpha of the normal M1 (body components M1_body), measured by autocollimator.
///   U = g / |g|                      (or g / g_survey with the known-|g| aid)
///   M1.U = U.M1                      (or cos(theta1), the mirror zenith angle, with that aid)
///   |M1 x U| = sqrt(1 - (M1.U)^2)
///   P = (M1 - (M1.U) U) / |M1 x U|   the unit projection of M1 on the horizontal plane
///       [ 1    0       0    ] [ U     ]
///   T = [ 0  sin a   cos a  ] [ P     ]     i.e. P = sin(a) E - cos(a) N
///       [ 0  -cos a  sin a  ] [ U x P ]
/// The rows of T are U, E, N in body components. The geometry degenerates when M1 is
/// vertical (|M1 x U| -> 0); level_geometry_check() refuses that before differentiating.
#include <Eigen/Core>

namespace isu {

/// T from the measured g_body (m/s^2) and the azimuth alpha_rad of mirror M1, with the aids named.
template <typename T>
Eigen::Matrix<T, 3, 3> level_alignment_matrix(const Eigen::Matrix<T, 3, 1>& g_body, const T& alpha_rad,
                                              const Eigen::Vector3d& mirror1_body, bool known_gravity,
                                              double gravity_survey, bool known_zenith, double zenith1_rad) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const Eigen::Matrix<T, 3, 1> U =
      known_gravity ? Eigen::Matrix<T, 3, 1>(g_body / T(gravity_survey)) : Eigen::Matrix<T, 3, 1>(g_body / sqrt(g_body.squaredNorm()));
  const Eigen::Matrix<T, 3, 1> M1 = mirror1_body.cast<T>();
  const T m1u = known_zenith ? T(std::cos(zenith1_rad)) : U.dot(M1);
  const T s = sqrt(T(1.0) - m1u * m1u);
  const Eigen::Matrix<T, 3, 1> P = (M1 - m1u * U) / s;
  const Eigen::Matrix<T, 3, 1> Q = U.cross(P);
  Eigen::Matrix<T, 3, 3> Tm;
  Tm.row(0) = U.transpose();
  Tm.row(1) = (sin(alpha_rad) * P + cos(alpha_rad) * Q).transpose();
  Tm.row(2) = (-cos(alpha_rad) * P + sin(alpha_rad) * Q).transpose();
  return Tm;
}

}  // namespace isu
