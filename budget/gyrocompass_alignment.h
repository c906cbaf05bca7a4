#pragma once
/// \file
/// Chart 4-2, gyrocompass alignment, templated on the scalar.
///
/// Inputs: the measured specific force g_body and earth rate w_body (body components).
///   U = g / |g|, W = w / |w|          (or divided by the surveyed |g|, Omega with those aids)
///   W.U = sum_k (W.B_k)(U.B_k)        (or sin(latitude) with the known-latitude aid)
///   |W x U| = sqrt(1 - (W.U)^2)
///   E = (W x U) / |W x U|,  N = U x E
/// The rows of T are U, E, N. The geometry degenerates at a pole (W parallel to U).
#include <Eigen/Core>

namespace isu {

/// T from the measured g_body (m/s^2) and w_body (rad/s), with the aids named.
template <typename T>
Eigen::Matrix<T, 3, 3> gyrocompass_alignment_matrix(const Eigen::Matrix<T, 3, 1>& g_body,
                                                    const Eigen::Matrix<T, 3, 1>& w_body, bool known_gravity,
                                                    double gravity_survey, bool known_earth_rate,
                                                    double earth_rate_survey, bool known_latitude,
                                                    double latitude_rad) {
  using std::sqrt;
  using V = Eigen::Matrix<T, 3, 1>;
  const V U = known_gravity ? V(g_body / T(gravity_survey)) : V(g_body / sqrt(g_body.squaredNorm()));
  const V W = known_earth_rate ? V(w_body / T(earth_rate_survey)) : V(w_body / sqrt(w_body.squaredNorm()));
  const T wu = known_latitude ? T(std::sin(latitude_rad)) : W.dot(U);
  const T s = sqrt(T(1.0) - wu * wu);
  const V E = W.cross(U) / s;
  const V N = U.cross(E);
  Eigen::Matrix<T, 3, 3> Tm;
  Tm.row(0) = U.transpose();
  Tm.row(1) = E.transpose();
  Tm.row(2) = N.transpose();
  return Tm;
}

}  // namespace isu
