#pragma once
/// \file
/// The calibration solve (the design card): every coefficient of every instrument from the
/// multi-position readings, by Ceres (Levenberg-Marquardt on autodiff cost functors built on
/// the same templated models as the budget), residuals whitened by each reading's one-sigma
/// (quantization and the noise model), optional robust loss; the covariance of the constants
/// from the column-pivoted QR of the whitened Jacobian at the fit. A coefficient that the plan does not observe is an error that names it,
/// or, with hold_unobservable, is held at its nominal value and reported as held.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>  // the readers and writers here take and give JSON; their files include json.hpp

#include "calibration/calibration_data.h"
#include "models/input_error.h"

namespace isu {

/// How the solve runs. calibrate() checks IsValid first and refuses invalid options (InputError
/// naming the field).
struct SolveOptions {
  bool hold_unobservable = false;  ///< A coefficient the plan does not observe is held at its nominal value (and reported held) instead of refused.
  bool robust = false;         ///< Huber loss on whitened residuals (scale 3)
  bool quantization = true;    ///< the readings are quantized (sets the whitening)

  /// Levenberg-Marquardt (Ceres). A solve that ends without converging within these is an error
  /// (NotConvergedError), never a covariance and a calibrated spec.
  enum class LinearSolver { kDenseQr, kDenseNormalCholesky };
  LinearSolver linear_solver = LinearSolver::kDenseQr;  ///< The linear solver of each step.
  int max_iterations = 100;            ///< 1 to 10000
  /// Relative decrease of the cost; (0, 1). 1e-10: the cost is chi^2 / 2 ~ dof / 2, and a remaining
  /// decrease below 1e-10 of it means a remaining step of about sqrt(dof) 1e-5 sigma (the decrease of
  /// chi^2 along a step of d sigma is d^2). Below that, the iterations only chase the round-off of
  /// the cost (relative 1e-11 for the 24-position plan: 11 of its 36 iterations were that).
  double function_tolerance = 1e-10;
  double gradient_tolerance = 1e-16;   ///< (0, 1)
  double parameter_tolerance = 1e-14;  ///< relative step; (0, 1)
  int threads = 1;                     ///< 1 to 1024

  /// The tolerances in (0, 1), iterations and threads in range; `why` names the field (SolveOptions.max_iterations, ...).
  bool IsValid(std::string* why) const;
};

/// The solve ran out of iterations or failed: exit status 3, with what to change.
class NotConvergedError : public GeometryError {
 public:
  using GeometryError::GeometryError;
};

/// One reading's residual after the fit.
struct ResidualEntry {
  ///@{
  /// The position's name and the sensor (gyro1, ..., accelerometer3).
  std::string position, sensor;
  ///@}
  double residual_counts = 0.0;  ///< measured - predicted
  double normalized = 0.0;       ///< over its one-sigma
};

/// A calibration solve's result: the constants, their covariance, the residuals and the fit's statistics.
struct CalibrationResult {
  Eigen::VectorXd estimate;      ///< display units, flat order
  Eigen::VectorXd one_sigma;     ///< display units
  Eigen::MatrixXd covariance;    ///< display units
  std::vector<bool> held;  ///< Per coefficient: held at its nominal value rather than estimated.
  std::vector<std::string> held_reason;  ///< Per coefficient: why it was held ("" when estimated).
  std::vector<ResidualEntry> residuals;  ///< Each reading's residual.
  double chi2 = 0.0;  ///< The sum of the whitened residuals' squares at the fit.
  int residual_count = 0;  ///< The number of readings.
  /// residual_count less the coefficients estimated: chi2's expectation when the readings fit.
  int degrees_of_freedom = 0;
  /// Said in the terminal and in the JSON: a chi2 far beyond its expectation (chi2_warning()).
  std::vector<std::string> warnings;
  int iterations = 0;  ///< Levenberg-Marquardt iterations.
  std::string termination;  ///< "convergence" (anything else is thrown as NotConvergedError)
  std::string solver_report;  ///< Ceres's brief report.
};

/// A chi-square of `chi2` on `dof` degrees of freedom far beyond its expectation (more than 5 of its
/// standard deviations, sqrt(2 dof), above dof: readings that do not belong to their plan, instrument or
/// noise model, as the hostile test's 5.7e8 for 144 readings) is a warning, "" otherwise.
std::string chi2_warning(double chi2, int dof);

/// Throws UnobservableError (a GeometryError) naming the coefficients a plan cannot observe.
CalibrationResult calibrate(const CalibrationReadings& readings, const SolveOptions& options);

/// The instrument spec for `isu budget`: nominal = estimates, one-sigma = posterior one-sigmas,
/// correlations from the covariance (|rho| >= 1e-3). A held coefficient was not estimated: it keeps
/// its prior one-sigma (from `prior`, else from the spec the readings were made with), not the 0 of
/// a value held fixed, and the spec lists it under "held" so that the budget says so.
nlohmann::json calibrated_spec_json(const CalibrationReadings& readings, const CalibrationResult& result,
                                    const InstrumentSpec* prior = nullptr);
/// The calibration as isu.calibration/1 (docs/calibration.md): the estimates, one-sigmas, residuals and the calibrated spec.
nlohmann::json calibration_to_json(const CalibrationReadings& readings, const CalibrationResult& result,
                                   const InstrumentSpec* prior = nullptr);
/// The prior one-sigma of coefficient i in display units: `prior`'s, else the readings' spec's.
double prior_one_sigma(const CalibrationReadings& readings, int i, const InstrumentSpec* prior = nullptr);

/// The noise model a calibration weighed its readings with, and its count-error assumption, for
/// the isu.calibration/1 "noise" object: {"model", "laboratory", "description", "quantization"}.
nlohmann::json readings_noise_json(const CalibrationReadings& rd);

}  // namespace isu
