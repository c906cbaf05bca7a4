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

RestErrorModel rest_error_model(const Earth& earth, const Mat3& C, const Mounting& mounting, const std::array<InstrumentNavNoise, 6>& noise,
                                VerticalChannel vertical, double tau_s) {
  KinematicState rest;
  rest.latitude_rad = earth.latitude_rad;
  rest.specific_force_ned = Vec3(0.0, 0.0, -earth.gravity_m_s2);
  return error_model(earth, rest, C, mounting, noise, vertical, tau_s);
}

RestErrorModel error_model(const Earth& earth, const KinematicState& st, const Mat3& C, const Mounting& mounting,
                           const std::array<InstrumentNavNoise, 6>& noise, VerticalChannel vertical, double tau_s) {
  using namespace nav_state;
  const int n = kCount;
  RestErrorModel m;
  m.F = Eigen::MatrixXd::Zero(n, n);
  m.Qc = Eigen::MatrixXd::Zero(n, n);
  auto& F = m.F;
  const double L = st.latitude_rad, W = earth.earth_rate_rad_s, g = earth.gravity_m_s2, h = st.height_m;
  const EarthRadii R0 = wgs84_radii(L);
  const double RN = R0.north_m + h, RE = R0.east_m + h, tL = std::tan(L), cL = std::cos(L), sL = std::sin(L);
  const Vec3& v = st.velocity_ned;
  const Vec3 w_ie(W * cL, 0.0, -W * sL);
  const Vec3 w_en(v.y() / RE, -v.x() / RN, -v.y() * tL / RE);
  // The rate errors' dependence on the velocity and position errors, columns [dv (3), dp (3)].
  Eigen::Matrix<double, 3, 6> dw_ie = Eigen::Matrix<double, 3, 6>::Zero(), dw_en = Eigen::Matrix<double, 3, 6>::Zero();
  dw_ie(0, 3) = -W * sL / RN;  // the latitude error dN / R_N
  dw_ie(2, 3) = -W * cL / RN;
  dw_en(0, 1) = 1.0 / RE;
  dw_en(0, 5) = v.y() / (RE * RE);
  dw_en(1, 0) = -1.0 / RN;
  dw_en(1, 5) = -v.x() / (RN * RN);
  dw_en(2, 1) = -tL / RE;
  dw_en(2, 3) = -v.y() / (RN * RE * cL * cL);
  dw_en(2, 5) = -tL * v.y() / (RE * RE);

  // Attitude: -w_in x psi, the frame-rate errors, and the gyro errors through C.
  F.block<3, 3>(kAttitude, kAttitude) = -cross_matrix(w_ie + w_en);
  F.block<3, 6>(kAttitude, kVelocity) = dw_ie + dw_en;
  F.block<3, 3>(kAttitude, kRate) = -C;
  // Velocity: the specific force on the attitude error, the accelerometer errors, Coriolis and the
  // rate errors acting on the velocity: -(2 dw_ie + dw_en) x v = v x (2 dw_ie + dw_en).
  F.block<3, 3>(kVelocity, kAttitude) = cross_matrix(st.specific_force_ned);
  F.block<3, 3>(kVelocity, kSpecificForce) = C;
  F.block<3, 3>(kVelocity, kVelocity) = -cross_matrix(2.0 * w_ie + w_en);
  F.block<3, 6>(kVelocity, kVelocity) += cross_matrix(v) * (2.0 * dw_ie + dw_en);
  // Position in metres: dN' = dv_N + v_N dD / R_N - v_D dN / R_N, dE' = dv_E + v_E tan L dN / R_N
  // + v_E dD / R_E - (v_D / R_E + v_N tan L / R_N) dE, dD' = dv_D.
  F.block<3, 3>(kPosition, kVelocity) = Mat3::Identity();
  F(kPosition + 0, kPosition + 2) += v.x() / RN;
  F(kPosition + 0, kPosition + 0) += -v.z() / RN;
  F(kPosition + 1, kPosition + 0) += v.y() * tL / RN;
  F(kPosition + 1, kPosition + 2) += v.y() / RE;
  F(kPosition + 1, kPosition + 1) += -v.z() / RE - v.x() * tL / RN;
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
  const double k_g = 2.0 * g / R0.mean_m();
  switch (vertical) {
    case VerticalChannel::kFree:
      F(vD, pD) += k_g;
      break;
    case VerticalChannel::kDamped: {
      // Characteristic polynomial (s + 1/tau)^3: k1 = 3/tau, k2 = 3/tau^2 + 2g/R, k3 = 1/tau^3.
      F(vD, pD) += k_g - (3.0 / (tau_s * tau_s) + k_g);
      F(pD, pD) += -3.0 / tau_s;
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
