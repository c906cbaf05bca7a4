#pragma once
/// \file
/// The nominal inputs of an alignment (true g and earth rate in body components, the
/// mirror angles) for a method, an orientation and a latitude, and the computation of T
/// from those inputs with additive errors x:
///   level, gyrocompass: x = [d(g.B1)/g, d(g.B2)/g, d(g.B3)/g, d(w.B1)/W, d(w.B2)/W, d(w.B3)/W]
///                       added to the raw body components before normalising;
///                       level also takes d(alpha), the error of the mirror azimuth.
///   mirror:             x = [d alpha1, d theta1, d alpha2, d theta2] (rad).
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>
#include <string>

#include <Eigen/Core>

#include "budget/alignment_method.h"
#include "budget/gyrocompass_alignment.h"
#include "budget/level_alignment.h"
#include "budget/mirror_alignment.h"
#include "models/earth.h"

namespace isu {

/// The nominal inputs of one alignment: the method, the site, T and the vectors T is computed from.
struct AlignmentGeometry {
  Method method = Method::kLevel;  ///< The alignment method.
  Earth earth;  ///< The site.
  AlignmentAids aids;  ///< The external references (known g, earth rate, latitude, zenith).
  Mat3 T_true = Mat3::Identity();  ///< The true alignment matrix (body to earth rows).
  Vec3 g_body = Vec3::Zero();  ///< m/s^2
  Vec3 w_body = Vec3::Zero();  ///< rad/s
  Vec3 mirror1_body = Vec3::UnitX();  ///< Mirror M1's normal in body components.
  Vec3 mirror2_body = Vec3::UnitY();  ///< Mirror M2's normal in body components.
  double alpha_rad = 0.0;                                    ///< level: azimuth of M1
  Eigen::Vector4d mirror_angles = Eigen::Vector4d::Zero();  ///< mirror: alpha1, theta1, alpha2, theta2

  /// The number of component errors x: 6, or 4 for mirror alignment.
  int input_count() const { return method == Method::kMirror ? 4 : 6; }
};

/// Throws GeometryError where the method degenerates (M1 vertical for level alignment,
/// earth rate parallel to the vertical for gyrocompass, parallel mirror normals).
AlignmentGeometry make_alignment_geometry(Method method, const Mat3& T_true, const Earth& earth,
                                          const AlignmentAids& aids, const Vec3& mirror1_body,
                                          const Vec3& mirror2_body);

/// Column labels of the sensitivity matrices for the method.
std::vector<std::string> alignment_input_names(Method method);

/// The computed T for component errors `x` (input_count() of them) and mirror-azimuth error `dalpha`; templated for automatic differentiation.
template <typename T>
Eigen::Matrix<T, 3, 3> perturbed_alignment(const AlignmentGeometry& geo, const T* x, const T& dalpha) {
  switch (geo.method) {
    case Method::kLevel: {
      Eigen::Matrix<T, 3, 1> g = geo.g_body.cast<T>();
      for (int k = 0; k < 3; ++k) g[k] += T(geo.earth.gravity_m_s2) * x[k];
      const double zenith1 = std::acos(std::clamp(geo.T_true.row(0).dot(geo.mirror1_body), -1.0, 1.0));
      return level_alignment_matrix<T>(g, T(geo.alpha_rad) + dalpha, geo.mirror1_body, geo.aids.known_gravity,
                                       geo.earth.gravity_m_s2, geo.aids.known_zenith, zenith1);
    }
    case Method::kGyrocompass: {
      Eigen::Matrix<T, 3, 1> g = geo.g_body.cast<T>(), w = geo.w_body.cast<T>();
      for (int k = 0; k < 3; ++k) {
        g[k] += T(geo.earth.gravity_m_s2) * x[k];
        w[k] += T(geo.earth.earth_rate_rad_s) * x[k + 3];
      }
      return gyrocompass_alignment_matrix<T>(g, w, geo.aids.known_gravity, geo.earth.gravity_m_s2,
                                             geo.aids.known_earth_rate, geo.earth.earth_rate_rad_s,
                                             geo.aids.known_latitude, geo.earth.latitude_rad);
    }
    case Method::kMirror:
      return mirror_alignment_matrix<T>(T(geo.mirror_angles[0]) + x[0], T(geo.mirror_angles[1]) + x[1],
                                        T(geo.mirror_angles[2]) + x[2], T(geo.mirror_angles[3]) + x[3],
                                        geo.mirror1_body, geo.mirror2_body);
  }
  return Eigen::Matrix<T, 3, 3>::Identity();
}

/// The exact (nonlinear) computed T for component errors x (size input_count()).
Mat3 computed_alignment(const AlignmentGeometry& geo, const Eigen::VectorXd& x, double dalpha = 0.0);

}  // namespace isu
