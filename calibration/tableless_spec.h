#pragma once
/// \file
/// From a table-less calibration to the Chart 6-1 instrument spec that `isu budget` reads
/// (docs/lab-data.md, "From a raw log to a budget").
///
/// The triads give, in the calibrated body frame (B1 along the accelerometer x axis, B2 in the plane of
/// its x and y axes), each channel's reading as raw_k = b_k + q_k . a (accelerometer k; q_k row k of
/// (T_a K_a)^-1) and raw_k = b_k + r_k . w (gyro k; r_k row k of (T_g K_g)^-1). Channel k is the
/// instrument whose input axis the spec's mounting puts along B_k. So:
///   input axis   A_k = q_k / |q_k|, G_k = r_k / |r_k|;
///   misalignment A_k . c / A_k . input for the accelerometer's cross axes c (misalignment_1, _2), and
///                G_k . S / G_k . I, G_k . O / G_k . I for the gyro's spin and output axes (the spec's
///                "G = normalise(I + (G.S) S + (G.O) O)");
///   scale factor ln |q_k| (ln |r_k|): its error is the relative error of the pulse weight (nominal 0);
///   bias         D0 = b_k / |q_k| (m/s^2), R = b_k / |r_k| (rad/s; the initial rest's mean, which holds
///                the earth rate: its one-sigma says so); in counts (b_k - b^_k) / |q^_k|, nominal 0, since
///                the counts' zero is the encoding's (32 768 of an unsigned channel), no sensor bias.
/// Their covariance is J C Jᵀ, C the triads' joint covariance (accelerometers 9, gyros 12, and the
/// gyro-accelerometer block), J the mapping's Jacobian by central differences. The terms a table-less
/// calibration cannot see (g-sensitivity, compliance, dynamic coupling, second and third order) keep the
/// prior's nominal and one-sigma and are listed as held; the prior's correlations among held terms stay.
#include <string>

#include <nlohmann/json_fwd.hpp>  // the readers and writers here take and give JSON; their files include json.hpp

#include "calibration/tableless_calibration.h"
#include "models/instrument_spec.h"

namespace isu {

/// The calibrated spec. `prior` supplies the mounting, the unseen terms, the noise and (when
/// `keep_pulse_output`) the pulse weights; a log's counts are samples, not pulses, so by default the
/// spec has no pulse output. InputError naming `prior_field` when the prior's input axes do not lie
/// along the calibrated body axes.
InstrumentSpec tableless_calibrated_spec(const TablelessResult& result, const InstrumentSpec& prior, const std::string& source,
                                         bool keep_pulse_output, const std::string& prior_field = "--spec");

/// Names, for each weakly determined or held parameter of `result`, the Chart 6-1 coefficient of
/// `mounting` it stands for (its own kind, scale factor, bias or misalignment, on the instrument it
/// belongs to: of that instrument's coefficients of the kind, the one whose variance it explains most,
/// each named once) and a target one-sigma for `isu design-plan --weak-from`: the median one-sigma the
/// log gave the triad's other parameters of the kind (relative for scale factors, SI for biases), i.e.
/// as well as the log determined the rest; a tenth of its own where there are none. Fills each entry's
/// `coefficient` and `design_target` ("gyro3.scale_factor=23ppm"). InputError naming `prior_field` for
/// a mounting off the calibrated axes.
void name_design_targets(TablelessResult& result, const Mounting& mounting, const std::string& prior_field = "--spec");

/// The prior a table-less calibration holds what the log cannot see at (TablelessOptions::prior): the
/// spec's one-sigmas of each instrument's bias, scale factor and misalignment (the larger of its two),
/// instrument k for axis k when the mounting puts its input axis along B_k, else the triad's largest
/// for every axis. `source` names the spec ("--spec imu.json").
TablelessPrior tableless_prior(const InstrumentSpec& spec, const std::string& source);

/// Whether the mounting puts instrument k's input axes (gyro and accelerometer) along B_k.
bool along_calibrated_axes(const Mounting& mounting);

/// Refuses (InputError naming `field`) a mounting whose instrument k's input axes do not lie along B_k.
void check_calibrated_frame_mounting(const Mounting& mounting, const std::string& field);

/// The mapped coefficients (flat indices into the Chart 6-1 list) and their covariance, for tests and
/// the JSON's record of the mapping.
struct TriadTerms {
  std::vector<int> index;  ///< The flat indices of the mapped coefficients.
  Eigen::VectorXd value;  ///< Their values (SI).
  Eigen::MatrixXd covariance;  ///< Their covariance (SI).
  /// d value / d (the 21 triad parameters: accelerometers 9, gyros 12), by central differences.
  Eigen::MatrixXd jacobian;
};
/// The table-less calibration's triads as Chart 6-1 coefficients of `mounting`; InputError naming `prior_field`.
TriadTerms triad_terms(const TablelessResult& result, const Mounting& mounting, const std::string& prior_field = "--spec");

}  // namespace isu
