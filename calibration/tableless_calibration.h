#pragma once
/// \file
/// Calibration without a rate table (Tedaldi, Pretto and Menegatti, ICRA 2014): a unit turned by hand
/// between static positions whose orientations are unknown (docs/lab-data.md, "Without a rate table").
///
/// Accelerometers: a = T_a K_a (raw - b_a), K_a = diag(s_x, s_y, s_z),
///   T_a = [1 -a_yz a_zy; 0 1 -a_zx; 0 0 1] (the body frame: B1 along the accelerometer x axis, B2 in
///   the plane of x and y), fitted so that every static interval measures the local gravity magnitude:
///   minimise sum_k (|a_k| - g)^2 over the 9 parameters.
/// Gyros: w = T_g K_g (raw - b_g), T_g = [1 -g_yz g_zy; g_xz 1 -g_zx; -g_xy g_yx 1], b_g the mean of the
///   initial rest (which holds the earth rate too, at most 7.3e-5 rad/s: the orientation is unknown). The
///   9 parameters of T_g K_g make the rotation integrated over each motion between static intervals
///   k and k+1 (quaternion Runge-Kutta of order 4 on the sample-to-sample linear interpolation of w)
///   carry the gravity direction the calibrated accelerometers measure at k into the one at k+1:
///   minimise sum_k |u_{k+1} - R_k^T u_k|^2.
/// Both by Ceres. The covariance of every estimate is formed in scaled coordinates with two scales of
/// the noise (calibration/least_squares_covariance.h, docs/lab-data.md "The one-sigmas"): a priori
/// from each interval's own scatter (and, for the gyros, their white noise over each motion, the rest's
/// bias, the earth rate the rest cannot tell from a bias, the hand's jitter at the motion's ends and the
/// accelerometers' own calibration), a posteriori SSR / (n - p); by default the larger.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "calibration/least_squares_covariance.h"
#include "imu_log/imu_log.h"
#include "imu_log/static_intervals.h"

namespace isu {

/// T_a K_a of the 9 accelerometer parameters [a_yz, a_zy, a_zx, s_x, s_y, s_z, ...] (the gyros' T_g K_g
/// is gyro_triad_matrix, rotation_preintegration.h).
Eigen::Matrix3d accel_triad_matrix(const double* p);

/// What a table-less calibration holds a parameter at when the log cannot see it (docs/lab-data.md,
/// "Parameters the log does not determine"): each axis's one-sigmas from the instrument's spec
/// (tableless_prior, tableless_spec.h). The nominal: 0 for an angle; in SI a scale of 1 and a bias of 0;
/// in counts, which have no nominal of their own, the median of the triad's three estimates (the axes of
/// one chip share their nominal sensitivity and offset).
struct TablelessPrior {
  std::string source;  ///< Where the one-sigmas come from ("--spec imu.json").
  ///@{
  /// Per axis x, y, z: the misalignment (rad; the larger of the instrument's two), the scale factor
  /// (relative) and the bias (m/s^2 or rad/s).
  Eigen::Vector3d accel_misalignment_rad = Eigen::Vector3d::Zero(), accel_scale_relative = Eigen::Vector3d::Zero(),
                  accel_bias_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_misalignment_rad = Eigen::Vector3d::Zero(), gyro_scale_relative = Eigen::Vector3d::Zero(),
                  gyro_bias_rad_s = Eigen::Vector3d::Zero();
  ///@}
};

/// How calibrate_without_table detects the static intervals and fits.
struct TablelessOptions {
  StaticOptions detection;  ///< The static-interval detector's settings (imu_log/static_intervals.h).
  double gravity_m_s2 = 9.80665;  ///< the local gravity magnitude
  int max_iterations = 200;  ///< The most iterations of each Ceres fit.
  /// The automatic threshold (detection.threshold_multiple empty) tries these multiples of s_init.
  std::vector<double> candidate_multiples = {2, 3, 4, 5, 6, 7, 8, 9, 10};
  /// What the detector finds from the data unless given (each false keeps detection's own value):
  /// the window, tried at each of candidate_windows_s with each multiple; the initial rest
  /// (find_initial_rest_s); the shortest interval (one window). The detections with at least 5
  /// degrees of freedom left to the accelerometer fit compete; the one whose fit scatters least wins.
  ///@{
  /// Whether the window, the initial rest and the shortest interval are found from the data.
  bool automatic_window = true, automatic_initial_rest = true, automatic_min_interval = true;
  ///@}
  std::vector<double> candidate_windows_s = {0.5, 1.0, 2.0};  ///< The windows (s) the automatic detector tries.
  /// Which noise scale the covariance takes (least_squares_covariance.h).
  SigmaFrom sigma_from = SigmaFrom::kLarger;
  /// A parameter is weakly determined when its one-sigma exceeds this fraction of its physical scale
  /// (1 rad for an angle, |s| for a scale factor, one g for an accelerometer bias), or when it dominates
  /// the weakest direction of the scaled information and that direction's singular value is below
  /// weak_ratio times the largest.
  double weak_fraction = 1e-2;
  double weak_ratio = 1e-3;  ///< The singular-value ratio below which the weakest direction is weak.
  /// With a prior, a parameter the log cannot see (a zero direction of the information), or one weakly
  /// determined whose one-sigma exceeds the prior's, is held at the prior's nominal with its one-sigma
  /// and the rest fitted again; without one, a parameter the log cannot see is refused.
  std::optional<TablelessPrior> prior;
  /// Gravity from 1 to 100 m/s^2, the detection options, at least 1 iteration.
  bool IsValid(std::string* why) const;
};

/// One sensor triad's calibration: physical = matrix (raw - bias), in the named frame.
struct TriadCalibration {
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();  ///< The bias, in the raw unit.
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();  ///< T K: physical per raw unit.
  ///@{
  /// The units of bias and matrix, and the frame of the calibrated output.
  std::string bias_unit, matrix_unit, frame;
  ///@}
  std::vector<std::string> names;  ///< the parameters (a_yz, ..., s_x, ..., b_x, ...)
  std::vector<std::string> units;  ///< Each parameter's unit.
  ///@{
  /// The parameters' estimates and one-sigmas, in `names`' order and `units`.
  Eigen::VectorXd estimate, one_sigma;
  ///@}
  Eigen::MatrixXd covariance;  ///< The parameters' covariance, in `units`.
  double residual_rms = 0.0;  ///< m/s^2 (accelerometers) or rad (direction, gyros)
  double residual_scale = 1.0;  ///< s = sqrt(SSR / (n - p)), the fit's own residual one-sigma
  int iterations = 0;  ///< Ceres iterations.
  int passes = 0;  ///< gyros: passes over the log's samples (rotation_preintegration.h)
  /// The two scales of the noise: the one-sigmas a priori and a posteriori, and which `covariance` is.
  ///@{
  /// One-sigmas from the prior noise and from the fit's own residuals.
  Eigen::VectorXd one_sigma_prior, one_sigma_fit;
  ///@}
  double prior_residual_scale = 0.0;  ///< the rms of the residuals' prior one-sigmas (m/s^2, or rad)
  double fit_to_prior = 0.0;          ///< the fit's reduced chi^2 against the prior noise
  int degrees_of_freedom = 0;         ///< n - p
  bool can_judge_itself = true;       ///< n - p >= 5
  std::string sigma_rule;             ///< which covariance is reported, and why
  /// Parameters the log leaves weakly determined, each with why and what would determine it.
  struct Weak {
    ///@{
    /// The parameter, why it is weak, and what would determine it.
    std::string name, reason, remedy;
    ///@}
    double one_sigma = 0.0;  ///< Its one-sigma.
    /// The Chart 6-1 coefficient it weighs on most and a target for isu design-plan
    /// (name_design_targets, tableless_spec.h); empty until named.
    ///@{
    /// "gyro3.scale_factor" and "gyro3.scale_factor=120ppm".
    std::string coefficient, design_target;
    ///@}
  };
  std::vector<Weak> weakly_determined;  ///< The weakly determined parameters.
  /// Parameters held at the prior (TablelessOptions::prior): their estimate is the prior's nominal,
  /// their one-sigma the prior's, and the others' covariance carries their uncertainty.
  struct Held {
    ///@{
    /// The parameter, why it is held, and what would determine it.
    std::string name, reason, remedy;
    ///@}
    ///@{
    /// The nominal it is held at and the prior's one-sigma (the parameter's unit); the one-sigma the
    /// log alone gave it (infinite when it cannot see it at all).
    double value = 0.0, one_sigma = 0.0, one_sigma_from_log = 0.0;
    ///@}
    ///@{
    /// As Weak's: the Chart 6-1 coefficient it weighs on most, and a design-plan target.
    std::string coefficient, design_target;
    ///@}
  };
  std::vector<Held> held_at_prior;  ///< The parameters held at the prior.
};

/// One static interval's residuals.
struct IntervalResidual {
  std::size_t interval = 0;  ///< The interval's index in the detection.
  ///@{
  /// |a| - g with the initial guess and calibrated
  double gravity_before_m_s2 = 0.0, gravity_after_m_s2 = 0.0;
  ///@}
  double direction_rad = 0.0;                                  ///< gyros: |u_k - R^T u_{k-1}| (0 for the first)
  double noise_m_s2 = 0.0;  ///< the one-sigma of |a| from this interval's sample scatter, over sqrt(samples)
};

/// A table-less calibration: the intervals found, both triads, the residuals and notes.
struct TablelessResult {
  StaticDetection detection;  ///< The static intervals the fits used.
  /// The detector's settings that found it (as given, or chosen: TablelessOptions).
  ///@{
  /// The window, initial rest and shortest interval (s).
  double detection_window_s = 0.0, detection_initial_rest_s = 0.0, detection_min_interval_s = 0.0;
  ///@}
  ///@{
  /// The accelerometers' and the gyros' calibration.
  TriadCalibration accel, gyro;
  ///@}
  std::vector<IntervalResidual> residuals;  ///< Each interval's residuals.
  ///@{
  /// The rms of |a| - g over the intervals, before and after (m/s^2).
  double gravity_rms_before = 0.0, gravity_rms_after = 0.0;
  ///@}
  double sample_noise_m_s2 = 0.0;  ///< the rms per-sample scatter of |a| in the static intervals (m/s^2)
  /// The gyro parameters' covariance with the accelerometers' (12 x 9): the gyro fit carries the
  /// gravity directions the calibrated accelerometers measure.
  Eigen::MatrixXd gyro_accel_covariance;
  std::vector<std::string> warnings;  ///< What the user should know of the result (weak parameters, a short rest, ...).
  std::vector<std::string> notes;  ///< what was chosen and why (the detector, the noise scale)
};

/// Throws InputError for invalid options or a log too short, UnobservableError-like GeometryError
/// when fewer than 9 static intervals (the accelerometer model's parameters) are found.
TablelessResult calibrate_without_table(const ImuLog& log, const TablelessOptions& options);

/// The same from intervals already found (a subset, or in another order: motions run between
/// consecutive intervals in the order given, integrated backwards in time where the next interval
/// comes earlier). The gyro bias is the initial rest's (the interval that starts the log), which must
/// be among them.
TablelessResult calibrate_from_intervals(const ImuLog& log, StaticDetection detection, const TablelessOptions& options);

}  // namespace isu
