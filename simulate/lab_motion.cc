#include "simulate/lab_motion.h"

#include <algorithm>
#include <cmath>

#include <boost/math/quadrature/gauss.hpp>

namespace isu {

Vec3 LabMotion::rotation_vector(double t) const {
  Vec3 phi = Vec3::Zero();
  for (const auto& h : harmonics) phi += h.amplitude_rad * std::sin(h.omega_rad_s * t + h.phase_rad) * h.axis_earth;
  return phi;
}

Vec3 LabMotion::rotation_rate(double t) const {
  Vec3 rate = Vec3::Zero();
  for (const auto& h : harmonics)
    rate += h.amplitude_rad * h.omega_rad_s * std::cos(h.omega_rad_s * t + h.phase_rad) * h.axis_earth;
  return rate;
}

Mat3 LabMotion::level_to_earth(double t) const {
  const Vec3 phi = rotation_vector(t);
  const double angle = phi.norm();
  if (angle == 0.0) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
}

IntervalMotionIntegrals integrate_interval(const LabMotion& motion, double t_begin, double t_end) {
  using Rule = boost::math::quadrature::gauss<double, 10>;
  // Sub-intervals of at most a twelfth of the shortest period: the 10-point rule is then
  // exact to rounding (the integrand is analytic, its phase changes by < 0.53 rad).
  double shortest_period = 1e300;
  for (const auto& h : motion.harmonics)
    if (h.omega_rad_s > 0.0) shortest_period = std::min(shortest_period, 2.0 * M_PI / h.omega_rad_s);
  const double length = t_end - t_begin;
  const int pieces = std::max(1, int(std::ceil(12.0 * length / shortest_period)));
  IntervalMotionIntegrals out;
  const auto& x = Rule::abscissa();
  const auto& w = Rule::weights();
  const double half = 0.5 * length / pieces;
  for (int p = 0; p < pieces; ++p) {
    const double centre = t_begin + (2 * p + 1) * half;
    for (std::size_t i = 0; i < x.size(); ++i) {
      // The rule stores the non-negative abscissae; the zero node (odd order) only once.
      for (const double sign : {1.0, -1.0}) {
        if (sign < 0.0 && x[i] == 0.0) continue;
        const double t = centre + sign * half * x[i];
        const Mat3 RLt = motion.level_to_earth(t).transpose();
        out.RLt += half * w[i] * RLt;
        out.rate_level += half * w[i] * (RLt * motion.rotation_rate(t));
      }
    }
  }
  return out;
}

}  // namespace isu
