#include "simulate/estimator_bank.h"

#include <cmath>

#include "budget/error_measures.h"
#include "budget/gyrocompass_alignment.h"
#include "budget/level_alignment.h"
#include "simulate/word_length.h"

namespace isu {
namespace {

// The simple average of K interval integrals: sum / (K dt), for `blocks` vectors.
LinearEstimate simple_average(int K, double dt, int blocks) {
  LinearEstimate e;
  e.M = Eigen::MatrixXd::Zero(3 * blocks, 3 * K * blocks);
  for (int b = 0; b < blocks; ++b)
    for (int k = 0; k < K; ++k) e.M.block<3, 3>(3 * b, 3 * K * b + 3 * k) = Mat3::Identity() / (K * dt);
  e.b = Eigen::VectorXd::Zero(3 * blocks);
  return e;
}

}  // namespace

EstimatorBank::EstimatorBank(const ScenarioSetup& setup, const std::vector<Estimator>& estimators) : setup_(setup) {
  const SimConfig& c = *setup.config;
  const int K = setup.window.K;
  const double D = setup.window.dt_s, g = c.earth.gravity_m_s2, W = c.earth.earth_rate_rad_s;
  // A little headroom above the nominal magnitudes, so a tilted vertical does not overflow.
  const double xa = power_of_two_range(1.01 * g * D), xw = power_of_two_range(1.01 * W * D);
  x_accel_.assign(std::size_t(3 * K), xa);
  x_accel_gyro_ = x_accel_;
  x_accel_gyro_.insert(x_accel_gyro_.end(), std::size_t(3 * K), xw);
  y_g_.assign(3, power_of_two_range(1.01 * g));
  y_gw_ = y_g_;
  y_gw_.insert(y_gw_.end(), 3, power_of_two_range(1.01 * W));
  average_g_ = simple_average(setup.window.K, setup.window.dt_s, 1);
  average_gw_ = simple_average(setup.window.K, setup.window.dt_s, 2);
  const PosteriorModel model(c, setup.T0, setup.window, setup.quantization);
  for (const Estimator e : estimators) {
    switch (e) {
      case Estimator::kB:
        linear_[e] = model.posterior_mean(MeasurementSet::kAccel, Target::kAverage, false);
        break;
      case Estimator::kC:
      case Estimator::kCD:
        linear_[Estimator::kC] = model.posterior_mean(MeasurementSet::kAccel, Target::kInstantaneous, false);
        break;
      case Estimator::kE:
        linear_[e] = model.posterior_mean(MeasurementSet::kAccelAndGyro, Target::kAverage, true);
        break;
      case Estimator::kCIterative:
      case Estimator::kCAsymptotic:
        iterative_[e] = iterative_estimator(model, setup.steps, e == Estimator::kCAsymptotic, c.prior.asymptotic_steps);
        break;
      default:
        break;
    }
  }
}

void EstimatorBank::apply(const LinearEstimate& e, const Eigen::Ref<const Eigen::VectorXd>& X, const Eigen::VectorXd& b, int bits,
                          WordRounding rounding, bool gyro_inputs, bool gyro_outputs, Eigen::VectorXd& y) const {
  apply_with_word_length(e.M, X, b, bits, rounding, gyro_inputs ? x_accel_gyro_ : x_accel_, gyro_outputs ? y_gw_ : y_g_, y);
}

Eigen::Ref<const Eigen::VectorXd> EstimatorBank::window_accel(const TrialData& d, int step) const {
  const int m = 3 * setup_.window.K;
  return d.accel.segment(step * m, m);
}

void EstimatorBank::window_accel_gyro(const TrialData& d, int step, Eigen::VectorXd& x) const {
  const int m = 3 * setup_.window.K;
  x.resize(2 * m);
  x << d.accel.segment(step * m, m), d.gyro.segment(step * m, m);
}

Mat3 EstimatorBank::level_matrix(const Vec3& g, const Mat3& T_true) const {
  // The autocollimator reads the azimuth of mirror 1 at the prediction time without error:
  // only the estimated g is under test.
  const Vec3& M1 = setup_.config->mirror1_body;
  const Vec3 m_earth = T_true * M1;
  const double alpha = std::atan2(m_earth[1], -m_earth[2]);
  return level_alignment_matrix<double>(g, alpha, M1, false, 0.0, false, 0.0);
}

void EstimatorBank::errors(const TrialData& data, Estimator estimator, int bits, WordRounding rounding,
                           std::vector<double>& out) const {
  const int steps = setup_.steps;
  out.assign(static_cast<std::size_t>(steps), 0.0);
  auto gyrocompass = [](const Eigen::VectorXd& gw) {
    return gyrocompass_alignment_matrix<double>(gw.head<3>(), gw.tail<3>(), false, 0.0, false, 0.0, false, 0.0);
  };
  if (estimator_is_iterative(estimator)) {
    const IterativeEstimator& it = iterative_.at(estimator);
    Eigen::VectorXd carried = it.carried0;  // the prior mean of the first window's state
    carried.head<6>() += data.prior_centre_offset;  // centred where this trial's prior is
    for (int j = 0; j < steps; ++j) {
      const Eigen::Ref<const Eigen::VectorXd> X = window_accel(data, j);
      const Eigen::MatrixXd& G = it.gains[std::size_t(j)];
      const Eigen::VectorXd s = it.start_map * carried;
      const Eigen::VectorXd Hs = it.H * s;
      const Eigen::VectorXd b = it.C * s - it.M[std::size_t(j)] * Hs;
      const Vec3 g = apply_with_word_length(it.M[std::size_t(j)], X, b, bits, rounding, x_accel_, y_g_);
      const Mat3& T_true = data.T_true_at_prediction[std::size_t(j)];
      out[std::size_t(j)] = exact_rotation_angle(T_true, level_matrix(g, T_true));
      carried = it.end_map * (s + G * (X - Hs));
    }
    return;
  }
  // A thread's buffers, reused from window to window and trial to trial.
  thread_local Eigen::VectorXd y, y2, xw, gw(6), b;
  // A posterior estimate's b for this trial's prior centre (the model's b when it is the nominal).
  auto b_of = [&](const LinearEstimate& e) -> const Eigen::VectorXd& {
    if (data.prior_centre_offset.isZero()) return e.b;
    b = e.b + e.B_static * data.prior_centre_offset;
    return b;
  };
  for (int j = 0; j < steps; ++j) {
    const Mat3& T_true = data.T_true_at_prediction[std::size_t(j)];
    Mat3 T_est;
    switch (estimator) {
      case Estimator::kA: {
        apply(average_g_, window_accel(data, j), average_g_.b, bits, rounding, false, false, y);
        T_est = level_matrix(y, T_true);
        break;
      }
      case Estimator::kB:
      case Estimator::kC: {
        const LinearEstimate& e = linear_.at(estimator);
        apply(e, window_accel(data, j), b_of(e), bits, rounding, false, false, y);
        T_est = level_matrix(y, T_true);
        break;
      }
      case Estimator::kD:
        window_accel_gyro(data, j, xw);
        apply(average_gw_, xw, average_gw_.b, bits, rounding, true, true, y);
        T_est = gyrocompass(y);
        break;
      case Estimator::kE: {
        const LinearEstimate& e = linear_.at(estimator);
        window_accel_gyro(data, j, xw);
        apply(e, xw, b_of(e), bits, rounding, true, true, y);
        T_est = gyrocompass(y);
        break;
      }
      case Estimator::kCD: {
        const LinearEstimate& c = linear_.at(Estimator::kC);
        window_accel_gyro(data, j, xw);
        apply(average_gw_, xw, average_gw_.b, bits, rounding, true, true, y2);  // g and w averages
        apply(c, window_accel(data, j), b_of(c), bits, rounding, false, false, y);  // g
        gw << y, y2.tail<3>();
        T_est = gyrocompass(gw);
        break;
      }
      default:
        break;
    }
    out[std::size_t(j)] = exact_rotation_angle(T_true, T_est);
  }
}

}  // namespace isu
