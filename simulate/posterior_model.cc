#include "simulate/posterior_model.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <unsupported/Eigen/MatrixFunctions>

#include "simulate/calibration_errors.h"

namespace isu {
namespace {

// Solves S X = B for symmetric positive-definite S after equilibrating its diagonal, so
// that accelerometer (m/s) and gyro (rad) rows of very different sizes stay accurate.
Eigen::MatrixXd spd_solve(const Eigen::MatrixXd& S, const Eigen::MatrixXd& B) {
  const Eigen::VectorXd d = S.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd Ss = d.asDiagonal() * S * d.asDiagonal();
  return d.asDiagonal() * Ss.ldlt().solve(d.asDiagonal() * B);
}

}  // namespace

PosteriorModel::PosteriorModel(const SimConfig& config, const Mat3& T0, const Window& window, const Quantization& q)
    : config_(config), T0_(T0), window_(window), q_(q) {
  const Vec3 g_E = config.earth.gravity_earth(), w_E = config.earth.earth_rate_earth();
  for (const auto& h : config.prior.motion) {
    u_.push_back(-T0.transpose() * h.axis_earth.cross(g_E));
    v_.push_back(-T0.transpose() * h.axis_earth.cross(w_E));
    h_body_.push_back(T0.transpose() * h.axis_earth);
    variance_.push_back(h.sigma_rad * h.sigma_rad);
  }
  if (config.sensors.calibration_errors)
    calibration_ = component_error_covariance(*config.sensors.calibration_errors, T0, config.earth);
  const int H = harmonic_count(), K = window.K, nb = 2 + 3 * K;
  const int n = 6 + H * nb;
  e0_ = Eigen::VectorXd::Zero(n);
  e0_.head<3>() = T0.transpose() * g_E;
  e0_.segment<3>(3) = T0.transpose() * w_E;

  // Static misalignment eps (earth components U, E, N): d m = T0^t [v]x eps.
  P0_ = Eigen::MatrixXd::Zero(n, n);
  Eigen::Matrix<double, 6, 3> J;
  J.topRows<3>() = T0.transpose() * cross_matrix(g_E);
  J.bottomRows<3>() = T0.transpose() * cross_matrix(w_E);
  const Vec3 eps_var(std::pow(config.prior.azimuth_sigma_rad, 2), std::pow(config.prior.tilt_sigma_rad, 2),
                     std::pow(config.prior.tilt_sigma_rad, 2));
  P0_.topLeftCorner<6, 6>() = J * eps_var.asDiagonal() * J.transpose();
  const Vec3 ug = T0.transpose() * config.earth.up_earth(), uw = T0.transpose() * config.earth.earth_rate_unit_earth();
  P0_.topLeftCorner<3, 3>() += std::pow(config.prior.gravity_sigma_m_s2, 2) * ug * ug.transpose();
  P0_.block<3, 3>(3, 3) += std::pow(config.prior.earth_rate_sigma_rad_s, 2) * uw * uw.transpose();

  for (int h = 0; h < H; ++h) {
    // Van Loan: the covariance of (state, integral of theta) gained over one interval.
    const double w = config.prior.motion[std::size_t(h)].omega_rad_s;
    const double zeta = config.prior.motion[std::size_t(h)].damping_ratio;
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero(), Qc = Eigen::Matrix3d::Zero();
    A(0, 1) = w;
    A(1, 0) = -w;
    A(1, 1) = -2.0 * zeta * w;
    A(2, 0) = 1.0;
    Qc(1, 1) = 4.0 * zeta * w * variance_[std::size_t(h)];
    Eigen::Matrix<double, 6, 6> VL = Eigen::Matrix<double, 6, 6>::Zero();
    VL.topLeftCorner<3, 3>() = -A * window.dt_s;
    VL.topRightCorner<3, 3>() = Qc * window.dt_s;
    VL.bottomRightCorner<3, 3>() = A.transpose() * window.dt_s;
    const Eigen::Matrix<double, 6, 6> E = VL.exp();
    const Eigen::Matrix3d Phi_aug = E.bottomRightCorner<3, 3>().transpose();
    Eigen::Matrix3d Qa = Phi_aug * E.topRightCorner<3, 3>();
    Qa = 0.5 * (Qa + Qa.transpose());
    q_aug_.push_back(Qa);

    std::vector<Eigen::MatrixXd> xs;
    std::vector<Eigen::RowVectorXd> integrals;
    boundary_maps(h, xs, integrals);
    x_maps_.push_back(xs);
    integral_maps_.push_back(integrals);
    const int o = block(h);
    P0_.block<2, 2>(o, o) = variance_[std::size_t(h)] * Eigen::Matrix2d::Identity();
    for (int k = 0; k < K; ++k) P0_.block<3, 3>(o + 2 + 3 * k, o + 2 + 3 * k) = Qa;
  }
}

Eigen::Matrix2d PosteriorModel::phi(int h, double tau) const {
  const double w = config_.prior.motion[std::size_t(h)].omega_rad_s;
  const double zeta = config_.prior.motion[std::size_t(h)].damping_ratio;
  const double wd = w * std::sqrt(1.0 - zeta * zeta);
  Eigen::Matrix2d B;
  B << zeta * w, w, -w, -zeta * w;
  return std::exp(-zeta * w * tau) * (std::cos(wd * tau) * Eigen::Matrix2d::Identity() + std::sin(wd * tau) / wd * B);
}

Eigen::RowVector2d PosteriorModel::phi_integral_row(int h, double tau) const {
  const double w = config_.prior.motion[std::size_t(h)].omega_rad_s;
  const double zeta = config_.prior.motion[std::size_t(h)].damping_ratio;
  Eigen::Matrix2d Finv;  // inverse of F = w [[0, 1], [-1, -2 zeta]]
  Finv << -2.0 * zeta, -1.0, 1.0, 0.0;
  return (Finv / w * (phi(h, tau) - Eigen::Matrix2d::Identity())).row(0);
}

void PosteriorModel::boundary_maps(int h, std::vector<Eigen::MatrixXd>& xs, std::vector<Eigen::RowVectorXd>& integrals) const {
  const int K = window_.K, nb = 2 + 3 * K;
  const Eigen::Matrix2d Phi = phi(h, window_.dt_s);
  const Eigen::RowVector2d Psi = phi_integral_row(h, window_.dt_s);
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(2, nb);
  X.leftCols<2>().setIdentity();
  xs.push_back(X);
  for (int k = 0; k < K; ++k) {
    Eigen::RowVectorXd I = Psi * X;
    I[2 + 3 * k + 2] += 1.0;
    integrals.push_back(I);
    X = Phi * X;
    X.block<2, 2>(0, 2 + 3 * k) += Eigen::Matrix2d::Identity();
    xs.push_back(X);
  }
}

Eigen::MatrixXd PosteriorModel::H(MeasurementSet set) const {
  const int K = window_.K, nb = 2 + 3 * K;
  const double D = window_.dt_s;
  const bool gyro = set == MeasurementSet::kAccelAndGyro;
  Eigen::MatrixXd Hm = Eigen::MatrixXd::Zero(3 * K * (gyro ? 2 : 1), size());
  for (int k = 0; k < K; ++k) {
    Hm.block<3, 3>(3 * k, 0) = D * Mat3::Identity();
    if (gyro) Hm.block<3, 3>(3 * K + 3 * k, 3) = D * Mat3::Identity();
    for (int h = 0; h < harmonic_count(); ++h) {
      const auto& I = integral_maps_[std::size_t(h)][std::size_t(k)];
      Hm.block(3 * k, block(h), 3, nb) = u_[std::size_t(h)] * I;
      if (!gyro) continue;
      Hm.block(3 * K + 3 * k, block(h), 3, nb) = v_[std::size_t(h)] * I;
      if (config_.sensors.gyro_senses_lab_rotation) {
        const auto& xs = x_maps_[std::size_t(h)];
        const Eigen::RowVectorXd dtheta = xs[std::size_t(k + 1)].row(0) - xs[std::size_t(k)].row(0);
        Hm.block(3 * K + 3 * k, block(h), 3, nb) += h_body_[std::size_t(h)] * dtheta;
      }
    }
  }
  return Hm;
}

Eigen::MatrixXd PosteriorModel::R(MeasurementSet set) const {
  const int K = window_.K;
  const double D = window_.dt_s;
  const bool gyro = set == MeasurementSet::kAccelAndGyro;
  const int m = 3 * K * (gyro ? 2 : 1);
  Eigen::MatrixXd Rm = Eigen::MatrixXd::Zero(m, m);
  const Vec3 g_E = config_.earth.gravity_earth(), w_E = config_.earth.earth_rate_earth();
  // HF tilt noise about N and E: d(v.B) = T0^t [v]x delta.
  Eigen::Matrix<double, 3, 2> NE;
  NE.col(0) = Vec3::UnitZ();
  NE.col(1) = Vec3::UnitY();
  const Eigen::Matrix<double, 3, 2> Ag = T0_.transpose() * cross_matrix(g_E) * NE;
  const Eigen::Matrix<double, 3, 2> Aw = T0_.transpose() * cross_matrix(w_E) * NE;
  const GaussMarkovInterval hf(config_.lab.hf, D), acc(config_.sensors.accel_noise, D), gyr(config_.sensors.gyro_noise, D);
  const bool counter = config_.sensors.quantization_mode == QuantizationMode::kCounter;
  const double qa2 = q_.accel_quantum_m_s * q_.accel_quantum_m_s / 12.0, qw2 = q_.gyro_quantum_rad * q_.gyro_quantum_rad / 12.0;
  for (int j = 0; j < K; ++j)
    for (int k = 0; k < K; ++k) {
      const int lag = std::abs(j - k);
      const double chf = config_.lab.hf.active() ? hf.integral_covariance(lag) : 0.0;
      // Quantization: independent per interval, or (counter) differences of independent
      // errors of the cumulative count.
      const double qshape = counter ? (lag == 0 ? 2.0 : lag == 1 ? -1.0 : 0.0) : (lag == 0 ? 1.0 : 0.0);
      Mat3 gg = chf * Ag * Ag.transpose() + qshape * qa2 * Mat3::Identity();
      if (config_.sensors.accel_noise.active()) gg += acc.integral_covariance(lag) * Mat3::Identity();
      if (calibration_) gg += D * D * calibration_->topLeftCorner<3, 3>();
      Rm.block<3, 3>(3 * j, 3 * k) = gg;
      if (!gyro) continue;
      Mat3 ww = chf * Aw * Aw.transpose() + qshape * qw2 * Mat3::Identity();
      if (config_.sensors.gyro_noise.active()) ww += gyr.integral_covariance(lag) * Mat3::Identity();
      Mat3 gw = chf * Ag * Aw.transpose();
      if (calibration_) {
        ww += D * D * calibration_->bottomRightCorner<3, 3>();
        gw += D * D * calibration_->topRightCorner<3, 3>();
      }
      Rm.block<3, 3>(3 * K + 3 * j, 3 * K + 3 * k) = ww;
      Rm.block<3, 3>(3 * j, 3 * K + 3 * k) = gw;
      Rm.block<3, 3>(3 * K + 3 * k, 3 * j) = gw.transpose();
    }
  return Rm;
}

Eigen::MatrixXd PosteriorModel::C(Target target, bool with_earth_rate) const {
  const int K = window_.K, nb = 2 + 3 * K;
  const double T = K * window_.dt_s;
  Eigen::MatrixXd Cm = Eigen::MatrixXd::Zero(with_earth_rate ? 6 : 3, size());
  Cm.block<3, 3>(0, 0) = Mat3::Identity();
  if (with_earth_rate) Cm.block<3, 3>(3, 3) = Mat3::Identity();
  for (int h = 0; h < harmonic_count(); ++h) {
    Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(nb);
    if (target == Target::kAverage) {
      for (const auto& I : integral_maps_[std::size_t(h)]) row += I / T;
    } else {  // the noise over the delay has zero mean: it does not move the estimate
      row = phi(h, config_.prediction_delay_s).row(0) * x_maps_[std::size_t(h)].back();
    }
    Cm.block(0, block(h), 3, nb) = u_[std::size_t(h)] * row;
    if (with_earth_rate) Cm.block(3, block(h), 3, nb) = v_[std::size_t(h)] * row;
  }
  return Cm;
}

LinearEstimate PosteriorModel::posterior_mean(MeasurementSet set, Target target, bool with_earth_rate) const {
  const Eigen::MatrixXd Hm = H(set), Cm = C(target, with_earth_rate);
  const Eigen::MatrixXd S = Hm * P0_ * Hm.transpose() + R(set);
  const Eigen::MatrixXd G = spd_solve(S, Hm * P0_).transpose();  // P0 H^t S^-1
  LinearEstimate e;
  e.M = Cm * G;
  e.b = Cm * (e0_ - G * (Hm * e0_));
  e.B_static = (Cm - e.M * Hm).leftCols(6);
  return e;
}

Eigen::MatrixXd PosteriorModel::carried_at_start() const {
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(carried_size(), size());
  S.topLeftCorner<6, 6>().setIdentity();
  for (int h = 0; h < harmonic_count(); ++h) S.block<2, 2>(6 + 2 * h, block(h)).setIdentity();
  return S;
}

Eigen::MatrixXd PosteriorModel::carried_at_end() const {
  const int nb = 2 + 3 * window_.K;
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(carried_size(), size());
  E.topLeftCorner<6, 6>().setIdentity();
  for (int h = 0; h < harmonic_count(); ++h) E.block(6 + 2 * h, block(h), 2, nb) = x_maps_[std::size_t(h)].back();
  return E;
}

Eigen::VectorXd PosteriorModel::extend_mean(const Eigen::VectorXd& carried) const {
  return carried_at_start().transpose() * carried;
}

Eigen::MatrixXd PosteriorModel::extend_covariance(const Eigen::MatrixXd& carried) const {
  const Eigen::MatrixXd S = carried_at_start();
  Eigen::MatrixXd P = S.transpose() * carried * S;
  for (int h = 0; h < harmonic_count(); ++h)
    for (int k = 0; k < window_.K; ++k) P.block<3, 3>(block(h) + 2 + 3 * k, block(h) + 2 + 3 * k) = q_aug_[std::size_t(h)];
  return P;
}

IterativeEstimator iterative_estimator(const PosteriorModel& model, int steps, bool asymptotic, int asymptotic_steps) {
  IterativeEstimator it;
  it.H = model.H(MeasurementSet::kAccel);
  it.C = model.C(Target::kInstantaneous, false);
  it.end_map = model.carried_at_end();
  it.start_map = model.carried_at_start().transpose();
  const Eigen::MatrixXd S0 = model.carried_at_start();
  it.carried0 = S0 * model.prior_mean();
  Eigen::MatrixXd Pc = S0 * model.prior_covariance() * S0.transpose();
  const Eigen::MatrixXd Rm = model.R(MeasurementSet::kAccel);
  const int n = model.size();
  Eigen::MatrixXd G;
  for (int j = 0; j < steps; ++j) {
    // The shortcut: after `asymptotic_steps` windows the covariance stands for its
    // asymptotic value (the source: it converges in two or three), so the gain is frozen.
    if (!asymptotic || j < asymptotic_steps) {
      const Eigen::MatrixXd Pe = model.extend_covariance(Pc);
      const Eigen::MatrixXd S = it.H * Pe * it.H.transpose() + Rm;
      G = spd_solve(S, it.H * Pe).transpose();
      const Eigen::MatrixXd IKH = Eigen::MatrixXd::Identity(n, n) - G * it.H;
      const Eigen::MatrixXd Pp = IKH * Pe * IKH.transpose() + G * Rm * G.transpose();  // Joseph form
      Pc = it.end_map * Pp * it.end_map.transpose();
    }
    it.gains.push_back(G);
  }
  for (const auto& gain : it.gains) it.M.push_back(it.C * gain);
  return it;
}

}  // namespace isu
