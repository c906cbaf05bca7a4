#pragma once
// The estimators of one scenario, set up before any data (as the source's laboratory would
// compute M and b), and their application to a trial: the estimated components, the
// alignment matrix from them (Chart 4-1 level alignment with the mirror azimuth, or Chart 4-2
// gyrocompass alignment) and the error, the exact total rotation angle between the
// estimated and the true earth frame at the prediction time (Section 5.1.4).
#include <map>
#include <vector>

#include "simulate/posterior_model.h"
#include "simulate/trial_data.h"

namespace isu {

class EstimatorBank {
 public:
  EstimatorBank(const ScenarioSetup& setup, const std::vector<Estimator>& estimators);

  // Per window, the total rotation error (rad) of `estimator` with `word_bits` (0: none).
  // Into `out` (resized to the windows), whose storage is reused.
  void errors(const TrialData& data, Estimator estimator, int word_bits, WordRounding rounding, std::vector<double>& out) const;

 private:
  // A view of the window's accelerometer integrals (no copy).
  Eigen::Ref<const Eigen::VectorXd> window_accel(const TrialData& d, int step) const;
  // The window's accelerometer then gyro integrals, into x (reused).
  void window_accel_gyro(const TrialData& d, int step, Eigen::VectorXd& x) const;
  Mat3 level_matrix(const Vec3& g, const Mat3& T_true) const;

  // e applied to X into y (reused).
  void apply(const LinearEstimate& e, const Eigen::Ref<const Eigen::VectorXd>& X, const Eigen::VectorXd& b, int bits,
             WordRounding rounding, bool gyro_inputs, bool gyro_outputs, Eigen::VectorXd& y) const;

  const ScenarioSetup& setup_;
  // Fixed-point ranges (word_length.h): of the accelerometer and gyro interval integrals,
  // of the g and w estimates.
  std::vector<double> x_accel_, x_accel_gyro_, y_g_, y_gw_;
  std::map<Estimator, LinearEstimate> linear_;
  LinearEstimate average_g_, average_gw_;
  std::map<Estimator, IterativeEstimator> iterative_;
};

}  // namespace isu
