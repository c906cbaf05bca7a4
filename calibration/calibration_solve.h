#pragma once
// The calibration solve (the design card): every coefficient of every instrument from the
// multi-position readings, by Ceres (Levenberg-Marquardt on autodiff cost functors built on
// the same templated models as the budget), residuals whitened by each reading's one-sigma
// (quantization and the noise model), optional robust loss; the covariance of the constants
// by ceres::Covariance. A coefficient that the plan does not observe is an error that names it,
// or, with hold_unobservable, is held at its nominal value and reported as held.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "calibration/calibration_data.h"

namespace isu {

struct SolveOptions {
  bool hold_unobservable = false;
  bool robust = false;         // Huber loss on whitened residuals (scale 3)
  bool quantization = true;    // the readings are quantized (sets the whitening)
};

struct ResidualEntry {
  std::string position, sensor;
  double residual_counts = 0.0;  // measured - predicted
  double normalized = 0.0;       // over its one-sigma
};

struct CalibrationResult {
  Eigen::VectorXd estimate;      // display units, flat order
  Eigen::VectorXd one_sigma;     // display units
  Eigen::MatrixXd covariance;    // display units
  std::vector<bool> held;
  std::vector<std::string> held_reason;
  std::vector<ResidualEntry> residuals;
  double chi2 = 0.0;
  int residual_count = 0;
  int iterations = 0;
  std::string solver_report;
};

// Throws UnobservableError (a GeometryError) naming the coefficients a plan cannot observe.
CalibrationResult calibrate(const CalibrationReadings& readings, const SolveOptions& options);

// The instrument spec for `isu budget`: nominal = estimates, one-sigma = posterior one-sigmas,
// correlations from the covariance (|rho| >= 1e-3).
nlohmann::json calibrated_spec_json(const CalibrationReadings& readings, const CalibrationResult& result);
nlohmann::json calibration_to_json(const CalibrationReadings& readings, const CalibrationResult& result);

}  // namespace isu
