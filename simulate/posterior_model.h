#pragma once
// The linear-Gaussian model behind the posterior-mean estimators B, C and E (Section 5.2,
// Equation 5-1: estimate = M X + b), derived in docs/simulation.md.
//
// The prior motion model: each LF motion of the laboratory, a tilt theta_h about its
// horizontal axis h, is a stationary stochastic oscillator (frequency w_h, damping ratio
// zeta, variance sigma_h^2):  theta'' + 2 zeta w theta' + w^2 theta = white noise,
// with state x = (theta, theta'/w) of stationary covariance sigma_h^2 I. zeta = 0 is the
// harmonic of unknown phase; zeta > 0 a band of width ~ 2 zeta w about it (the lab's
// measured LF spectrum is broad, Figure 5-2).
//
// Over a window of K intervals the model is exact in the vector
//   e = [m_g (3), m_w (3), per harmonic: x_0 (2), eta_0..eta_{K-1} (3 each)]
// with m the static body components of g and w_E, x_0 the oscillator state at the window
// start and eta_k the process noise of interval k (its effect on the state and on the
// integral of theta, Van Loan). To first order in the tilt,
//   g.B(t) = m_g + u_h theta_h(t),   u_h = -T0^t (h x g_E)
//   w.B(t) = m_w + v_h theta_h(t),   v_h = -T0^t (h x w_E)
// and the interval integrals are X = H e + n, n the HF-noise, sensor-noise, quantization
// (and calibration) errors of covariance R. With the prior N(e0, P0),
//   G = P0 H^t (H P0 H^t + R)^-1,  M = C G,  b = C (I - G H) e0
// for target rows C: the window average (B, E) or the value one delay after the window (C).
// All of it is computed before any data exist.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "simulate/sim_config.h"

namespace isu {

// y = M X + b.
struct LinearEstimate {
  Eigen::MatrixXd M;
  Eigen::VectorXd b;
  // d b / d (the prior mean's static part m_g, m_w): C (I - G H) on those six columns, so that a
  // trial whose prior is centred elsewhere has b + B_static * (its offset).
  Eigen::MatrixXd B_static;
};

// The measurements an estimator reads: the accelerometer integrals (level), or the
// accelerometer then the gyro integrals (gyrocompass).
enum class MeasurementSet { kAccel, kAccelAndGyro };
// Its target: the window average or the value at the prediction time (window end + delay).
enum class Target { kAverage, kInstantaneous };

class PosteriorModel {
 public:
  PosteriorModel(const SimConfig& config, const Mat3& T0, const Window& window, const Quantization& q);

  int size() const { return int(e0_.size()); }
  // The carried state [m_g, m_w, x per harmonic]: its size and the maps between it and e.
  int carried_size() const { return 6 + 2 * harmonic_count(); }
  const Eigen::VectorXd& prior_mean() const { return e0_; }
  const Eigen::MatrixXd& prior_covariance() const { return P0_; }

  Eigen::MatrixXd H(MeasurementSet set) const;
  Eigen::MatrixXd R(MeasurementSet set) const;
  Eigen::MatrixXd C(Target target, bool with_earth_rate) const;  // 3 (g) or 6 (g, w) rows

  LinearEstimate posterior_mean(MeasurementSet set, Target target, bool with_earth_rate) const;

  // e -> carried state at the window start (selection) and at the window end.
  Eigen::MatrixXd carried_at_start() const;
  Eigen::MatrixXd carried_at_end() const;
  // The prior of e given the carried state's mean and covariance at the window start.
  Eigen::VectorXd extend_mean(const Eigen::VectorXd& carried) const;
  Eigen::MatrixXd extend_covariance(const Eigen::MatrixXd& carried) const;

 private:
  int harmonic_count() const { return int(u_.size()); }
  int block(int h) const { return 6 + h * (2 + 3 * window_.K); }
  Eigen::Matrix2d phi(int h, double tau) const;
  Eigen::RowVector2d phi_integral_row(int h, double tau) const;  // e1^t int_0^tau phi
  // Oscillator state at interval boundaries k = 0..K and the interval integrals, as rows
  // over harmonic h's block of e.
  void boundary_maps(int h, std::vector<Eigen::MatrixXd>& x, std::vector<Eigen::RowVectorXd>& integral) const;

  const SimConfig& config_;
  Mat3 T0_;
  Window window_;
  Quantization q_;
  std::vector<Vec3> u_, v_, h_body_;
  std::vector<double> variance_;
  std::vector<std::vector<Eigen::MatrixXd>> x_maps_;
  std::vector<std::vector<Eigen::RowVectorXd>> integral_maps_;
  std::vector<Eigen::Matrix3d> q_aug_;  // per harmonic: covariance of eta_k
  std::optional<Eigen::Matrix<double, 6, 6>> calibration_;  // component-error covariance, once per model
  Eigen::VectorXd e0_;
  Eigen::MatrixXd P0_;
};

// The iterative posterior mean (C-iterative): each window's posterior, carried to the next
// window's start, is that window's prior. With `asymptotic`, the gain is frozen after
// `asymptotic_steps` windows, the covariance then standing for its asymptotic value. The
// carried state updates in double precision; the estimate y_j = M_j X_j + b_j, with
// M_j = C G_j and b_j = C (I - G_j H) e_j^-, is where the word length applies.
struct IterativeEstimator {
  Eigen::MatrixXd H, C, end_map;       // end_map: e -> carried state at the window end
  Eigen::MatrixXd start_map;           // carried state -> prior mean of e (with zeros)
  std::vector<Eigen::MatrixXd> gains;  // size(e) x m per window
  std::vector<Eigen::MatrixXd> M;      // C G_j
  Eigen::VectorXd carried0;
};

IterativeEstimator iterative_estimator(const PosteriorModel& model, int steps, bool asymptotic, int asymptotic_steps);

}  // namespace isu
