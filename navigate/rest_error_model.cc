#include "navigate/rest_error_model.h"

#include <cmath>

namespace isu {
Mat3 ned_from_uen() {
  Mat3 P;
  P << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  return P;
}

double EarthRadii::mean_m() const { return std::sqrt(north_m * east_m); }

EarthRadii wgs84_radii(double latitude_rad) {
  constexpr double a = 6378137.0, e2 = 6.69437999014e-3;
  const double s = std::sin(latitude_rad), w = 1.0 - e2 * s * s;
  return {a * (1.0 - e2) / (w * std::sqrt(w)), a / std::sqrt(w)};
}

RestErrorModel rest_error_model(const Earth& earth, const Mat3& C, const Mounting& mounting,
                                const std::array<InstrumentNavNoise, 6>& noise, VerticalChannel vertical, double tau_s) {
  using namespace nav_state;
  const int n = kCount;
  RestErrorModel m;
  m.F = Eigen::MatrixXd::Zero(n, n);
  m.Qc = Eigen::MatrixXd::Zero(n, n);
  auto& F = m.F;
  const double L = earth.latitude_rad, W = earth.earth_rate_rad_s, g = earth.gravity_m_s2;
  const EarthRadii R = wgs84_radii(L);
  const Vec3 w_ie(W * std::cos(L), 0.0, -W * std::sin(L));
  const Vec3 f(0.0, 0.0, -g);

  // Attitude: -w_ie x psi, the transport-rate error of the velocity error, the earth-rate error of the
  // latitude error, and the gyro errors through C.
  F.block<3, 3>(kAttitude, kAttitude) = -cross_matrix(w_ie);
  F(kAttitude + 0, kVelocity + 1) = 1.0 / R.east_m;
  F(kAttitude + 1, kVelocity + 0) = -1.0 / R.north_m;
  F(kAttitude + 2, kVelocity + 1) = -std::tan(L) / R.east_m;
  F(kAttitude + 0, kPosition + 0) = -W * std::sin(L) / R.north_m;
  F(kAttitude + 2, kPosition + 0) = -W * std::cos(L) / R.north_m;
  F.block<3, 3>(kAttitude, kRate) = -C;
  // Velocity: the specific force on the attitude error, the accelerometer errors, Coriolis.
  F.block<3, 3>(kVelocity, kAttitude) = cross_matrix(f);
  F.block<3, 3>(kVelocity, kSpecificForce) = C;
  F.block<3, 3>(kVelocity, kVelocity) = -2.0 * cross_matrix(w_ie);
  F.block<3, 3>(kPosition, kVelocity) = Mat3::Identity();
  // The instruments' Markov and random-walk biases act along their input axes.
  for (int k = 0; k < 6; ++k) {
    const bool gyro = k < 3;
    const Vec3 axis_ned = C * (gyro ? mounting.gyro[std::size_t(k)].input : mounting.accel[std::size_t(k - 3)].input);
    const int row = gyro ? kAttitude : kVelocity;
    const double sign = gyro ? -1.0 : 1.0;
    F.block<3, 1>(row, kMarkov + k) = sign * axis_ned;
    F.block<3, 1>(row, kRandomWalk + k) = sign * axis_ned;
    const InstrumentNavNoise& q = noise[std::size_t(k)];
    if (q.markov_sigma > 0.0 && q.markov_tau_s > 0.0) {
      F(kMarkov + k, kMarkov + k) = -1.0 / q.markov_tau_s;
      m.Qc(kMarkov + k, kMarkov + k) = 2.0 * q.markov_sigma * q.markov_sigma / q.markov_tau_s;
    }
    m.Qc(kRandomWalk + k, kRandomWalk + k) = q.random_walk * q.random_walk;
    // White noise: the same input axis into the attitude or the velocity error.
    m.Qc.block<3, 3>(row, row) += q.white * q.white * axis_ned * axis_ned.transpose();
  }
  // The vertical channel.
  const int vD = kVelocity + 2, pD = kPosition + 2;
  const double k_g = 2.0 * g / R.mean_m();
  switch (vertical) {
    case VerticalChannel::kFree:
      F(vD, pD) = k_g;
      break;
    case VerticalChannel::kDamped: {
      // Characteristic polynomial (s + 1/tau)^3: k1 = 3/tau, k2 = 3/tau^2 + 2g/R, k3 = 1/tau^3.
      F(vD, pD) = k_g - (3.0 / (tau_s * tau_s) + k_g);
      F(pD, pD) = -3.0 / tau_s;
      F(vD, kBaro) = -1.0;
      F(kBaro, pD) = 1.0 / (tau_s * tau_s * tau_s);
      break;
    }
    case VerticalChannel::kNone:
      for (int s : {vD, pD, kBaro}) {
        F.row(s).setZero();
        F.col(s).setZero();
        m.Qc.row(s).setZero();
        m.Qc.col(s).setZero();
      }
      break;
  }
  return m;
}

}  // namespace isu
