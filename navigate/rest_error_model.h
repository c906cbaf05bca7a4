#pragma once
/// \file
/// The phi-angle error equations of a strapdown system at rest, in north-east-down (docs/navigation.md):
///   psi'  = -w_ie x psi + dw_en + dw_ie - C db_w
///   dv'   = f x psi + C db_f - 2 w_ie x dv + dg
///   dp'   = dv
/// psi the attitude error (the computed frame is (I - [psi x]) C_b^n), w_ie = Omega (cos L, 0, -sin L),
/// f = (0, 0, -g), dw_en = (dv_E / R_E, -dv_N / R_N, -tan L dv_E / R_E), dw_ie = -Omega dp_N / R_N (sin L, 0,
/// cos L), dg = (0, 0, 2 g dp_D / R) (free vertical); the sensor errors db_w, db_f in body components: a
/// random constant per axis (the calibration error), a first-order Markov bias and a random walk per
/// instrument along its input axis, and white noise. F is constant at rest.
#include <array>

#include <Eigen/Core>

#include "models/earth.h"
#include "models/mounting.h"
#include "navigate/navigation.h"

namespace isu {

/// Where each state sits in the state vector.
namespace nav_state {
inline constexpr int kAttitude = 0;      ///< psi, north, east, down (rad)
inline constexpr int kVelocity = 3;      ///< dv, north, east, down (m/s)
inline constexpr int kPosition = 6;      ///< dp, north, east, down (m)
inline constexpr int kBaro = 9;          ///< the damped vertical loop's acceleration state (m/s^2)
inline constexpr int kSpecificForce = 10;  ///< the constant specific-force error, body (m/s^2)
inline constexpr int kRate = 13;         ///< the constant rate error, body (rad/s)
inline constexpr int kMarkov = 16;       ///< Markov bias per instrument: gyros 1..3 (rad/s), accelerometers 1..3 (m/s^2)
inline constexpr int kRandomWalk = 22;   ///< random-walk bias per instrument, as kMarkov
inline constexpr int kCount = 28;
}  // namespace nav_state

/// One instrument's noise as the error model takes it (SI; 0 = absent).
struct InstrumentNavNoise {
  double white = 0.0;          ///< angle (velocity) random walk N: rad/sqrt(s) (m/s/sqrt(s))
  double markov_sigma = 0.0;   ///< the Markov bias's stationary one-sigma: rad/s (m/s^2)
  double markov_tau_s = 0.0;   ///< its correlation time (s)
  double random_walk = 0.0;    ///< rate (acceleration) random walk K: rad/s/sqrt(s) (m/s^2/sqrt(s))
};

/// The WGS-84 meridian and prime-vertical radii of curvature at a latitude (m), at zero height.
struct EarthRadii {
  double north_m = 0.0;  ///< R_N, meridian
  double east_m = 0.0;   ///< R_E, prime vertical
  double mean_m() const;  ///< sqrt(R_N R_E)
};
/// The radii at `latitude_rad`.
EarthRadii wgs84_radii(double latitude_rad);

/// The dynamics and the white-noise intensity of the error states at rest.
struct RestErrorModel {
  Eigen::MatrixXd F;   ///< nav_state::kCount square
  Eigen::MatrixXd Qc;  ///< E[w w^T] per unit time, the same size
};

/// Where the vehicle is and how it moves, during one step (the dynamics are taken as constant over it).
struct KinematicState {
  double latitude_rad = 0.0;  ///< geodetic latitude L
  double height_m = 0.0;      ///< height above the ellipsoid h
  Vec3 velocity_ned = Vec3::Zero();  ///< v (m/s)
  Vec3 specific_force_ned = Vec3::Zero();  ///< f (m/s^2); at rest (0, 0, -g)
};

/// The model of a moving vehicle (T&W sec. 12.2 with the position error in metres): besides the terms
/// at rest, the transport rate and its error, -(2 dw_ie + dw_en) x v, and the position rates'
/// dependence on v. At rest (v = 0, f = (0, 0, -g)) it is rest_error_model's. The constant-error states
/// (kSpecificForce, kRate) act through C as at rest: a caller that sets them per step carries errors
/// that change along the trajectory.
RestErrorModel error_model(const Earth& earth, const KinematicState& state, const Mat3& C_ned_from_body, const Mounting& mounting,
                           const std::array<InstrumentNavNoise, 6>& noise, VerticalChannel vertical, double vertical_time_constant_s);

/// The model at `earth` for a body at `C_ned_from_body` with the instruments of `mounting` and their
/// noise (gyros 1..3, then accelerometers 1..3).
RestErrorModel rest_error_model(const Earth& earth, const Mat3& C_ned_from_body, const Mounting& mounting,
                                const std::array<InstrumentNavNoise, 6>& noise, VerticalChannel vertical,
                                double vertical_time_constant_s);

/// North-east-down components from up-east-north ones (a proper rotation).
Mat3 ned_from_uen();

}  // namespace isu
