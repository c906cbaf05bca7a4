#pragma once
/// \file
/// The earth frame and its two reference vectors, with the conventions of docs/conventions.md:
///   E1 = U (up), E2 = E (east), E3 = N (north), right-handed (U x E = N).
///   g points up (the reaction to gravity that accelerometers sense at rest).
///   omega_E = Omega (sin(phi) U + cos(phi) N) at geodetic latitude phi.
/// The source writes lambda for the colatitude: cos(lambda) = sin(phi).
#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace isu {

/// A 3-vector (earth or body components, as its name says).
using Vec3 = Eigen::Vector3d;
/// A 3 x 3 matrix.
using Mat3 = Eigen::Matrix3d;

/// The cross-product matrix [v x]: cross_matrix(v) u = v x u.
inline Mat3 cross_matrix(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

/// The laboratory site: latitude, gravity and earth rate (docs/conventions.md).
struct Earth {
  double latitude_rad = 0.0;  ///< Geodetic latitude phi (rad).
  double gravity_m_s2 = 0.0;  ///< The magnitude of g (m/s^2).
  double earth_rate_rad_s = 0.0;  ///< Omega (rad/s).

  /// The source's laboratory: latitude 45 deg, g = 1 standard g, Omega = 15 deg/h.
  static Earth source_default();

  /// U in earth components: (1, 0, 0).
  Vec3 up_earth() const { return Vec3(1.0, 0.0, 0.0); }
  /// Unit vector along earth rate, W = omega_E / Omega, in earth components (U, E, N).
  Vec3 earth_rate_unit_earth() const;
  /// g in earth components (m/s^2): g up.
  Vec3 gravity_earth() const { return gravity_m_s2 * up_earth(); }
  /// omega_E in earth components (rad/s).
  Vec3 earth_rate_earth() const { return earth_rate_rad_s * earth_rate_unit_earth(); }
};

/// Throws InputError, naming the given field, when the latitude is outside [-90, 90] deg,
/// g outside [0.01, 10] g, or Omega outside [0.001, 10000] deg/h.
void validate(const Earth& earth, const std::string& latitude_field, const std::string& gravity_field,
              const std::string& earth_rate_field);

/// The earth of a front end's options: the source's, at `latitude_deg`, with an earth rate and a
/// gravity given as quantity texts ("15 deg/h", "1 g") when given; validated, naming the fields.
struct EarthFields {
  ///@{
  /// The field names messages use for the latitude, gravity and earth rate.
  std::string latitude = "latitude", gravity = "gravity", earth_rate = "earth_rate";
  ///@}
};
/// The earth at `latitude_deg` with the earth rate and gravity texts given; InputError naming the field.
Earth earth_from_text(double latitude_deg, const std::optional<std::string>& earth_rate, const std::optional<std::string>& gravity,
                      const EarthFields& fields = {});

}  // namespace isu
