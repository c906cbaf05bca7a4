#pragma once
/// \file
/// Low-frequency rotational motion of the laboratory (Section 5.1.1): harmonic motions
///   theta_h(t) = A_h sin(w_h t + phase_h)   about horizontal axes h (earth components),
/// combined into the rotation vector phi(t) = sum_h theta_h(t) h. The level frame L moves
/// with the laboratory: v_earth = R_L(t) v_level, R_L = exp([phi]x) (Rodrigues, exact).
/// The body is fixed in the level frame, so the true alignment matrix is
///   T_true(t) = R_L(t) T_static.
/// The sensors integrate g.B and w_E.B over each sample interval; with T_static factored
/// out, the integrals need only  int R_L(t)^t dt  (3x3), computed once per interval by
/// composite Gauss-Legendre quadrature, exact to rounding for these smooth motions.
#include <vector>

#include "models/earth.h"

namespace isu {

/// One harmonic tilt of the laboratory.
struct HarmonicMotion {
  double amplitude_rad = 0.0;  ///< Amplitude A (rad).
  double omega_rad_s = 0.0;  ///< Angular frequency omega (rad/s).
  double phase_rad = 0.0;             ///< theta(t) = A sin(omega t + phase)
  Vec3 axis_earth = Vec3::UnitY();    ///< unit, horizontal (U component 0)
};

/// The laboratory's low-frequency rotational motion: a sum of harmonic tilts.
struct LabMotion {
  std::vector<HarmonicMotion> harmonics;  ///< The harmonic motions, summed.

  Vec3 rotation_vector(double t) const;       ///< phi(t), rad, earth components
  Vec3 rotation_rate(double t) const;         ///< d phi / dt, rad/s
  Mat3 level_to_earth(double t) const;        ///< R_L(t)
};

/// What the sensors integrate over one sample interval.
struct IntervalMotionIntegrals {
  Mat3 RLt = Mat3::Zero();          ///< int R_L(t)^t dt over the interval (s)
  Vec3 rate_level = Vec3::Zero();   ///< int R_L(t)^t dphi/dt dt (rad): the lab's own rotation
};

/// The integrals over [t_begin, t_end] (s), by composite Gauss-Legendre quadrature.
IntervalMotionIntegrals integrate_interval(const LabMotion& motion, double t_begin, double t_end);

}  // namespace isu
