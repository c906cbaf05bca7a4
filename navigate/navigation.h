#pragma once
/// \file
/// What the calibration costs in navigation (issue 33, docs/navigation.md): the free-inertial error of
/// a strapdown system at rest at its alignment site, by linear covariance propagation of the phi-angle
/// error equations in north-east-down (Titterton & Weston, Strapdown Inertial Navigation Technology,
/// 2nd ed., sec. 12.2; Britting, Inertial Navigation Systems Analysis, ch. 4-5), with the Schuler loop,
/// the earth-rate couplings and the vertical channel (free, left out, or baro-damped).
///
/// The sensor errors are the spec's: every Chart 6-1 coefficient's calibration error acts through the
/// body's specific force and rate exactly as it acts on the alignment (the budget's component
/// sensitivities), the datasheet noise terms as white noise (angle and velocity random walk), first-order
/// Markov bias instability and rate (acceleration) random walk. The initial attitude error is, by
/// default, the alignment budget's own linear function of the same coefficient errors, so the joint
/// covariance of the initial attitude and the sensor errors is exact (InitialAttitude::kAligned).
///
/// Units: SI in the structs (m, m/s, rad, s); navigation_to_json gives isu.navigate/1.
///
/// Errors: InputError (NavigateOptions::IsValid names the field), GeometryError (the alignment method
/// singular at that orientation or latitude).
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "budget/budget.h"
#include "navigate/trajectory.h"

namespace isu {

/// The vertical channel: free (unstable, as cosh(sqrt(2g/R) t)), left out, or damped by a barometric
/// altitude (a third-order loop, Titterton & Weston sec. 12.3.3).
enum class VerticalChannel { kFree, kNone, kDamped };
/// "free", "none" or "damped".
const char* vertical_channel_name(VerticalChannel v);
/// The channel a name gives; an InputError naming `field` otherwise.
VerticalChannel parse_vertical_channel(const std::string& text, const std::string& field);

/// Where the initial attitude error comes from: the alignment, correlated with the sensor errors that
/// caused it (kAligned); none (kPerfect); the alignment's one-sigmas, uncorrelated (kIndependent).
enum class InitialAttitude { kAligned, kPerfect, kIndependent };
/// "aligned", "perfect" or "independent".
const char* initial_attitude_name(InitialAttitude i);
/// The choice a name gives; an InputError naming `field` otherwise.
InitialAttitude parse_initial_attitude(const std::string& text, const std::string& field);

/// What to navigate: the instrument, site, orientation and alignment (as isu budget takes them), the
/// initial attitude, the vertical channel and the times.
struct NavigateOptions {
  /// The spec, earth, aids, data time (the alignment's noise part) and laboratory, as for isu budget;
  /// its orientations and methods are not read (`orientation`, `method`).
  BudgetRequest budget;
  /// The body's orientation at rest during the alignment and the navigation.
  Orientation orientation = nominal_case(1, Earth::source_default().latitude_rad);
  /// The alignment method.
  Method method = Method::kGyrocompass;
  /// Where the initial attitude error comes from.
  InitialAttitude initial = InitialAttitude::kAligned;
  /// The vertical channel.
  VerticalChannel vertical = VerticalChannel::kNone;
  /// The barometric loop's time constant (s), for VerticalChannel::kDamped.
  double vertical_time_constant_s = 100.0;
  /// The navigation time (s), 1 s to 30 days.
  double duration_s = 3600.0;
  /// The time between output points (s): the covariance is given at every multiple of it and at the end.
  double output_interval_s = 60.0;
  /// The longest step of the discretisation (s). At rest the dynamics are constant and every step is
  /// exact (Van Loan); the step only bounds the interval one matrix exponential spans.
  double step_s = 1.0;
  /// The trajectory to linearise about (navigate/trajectory.h); none: at rest at the alignment site.
  /// Along it the dynamics are taken as constant over each interval between its samples, and the
  /// duration is the trajectory's. A recorded trajectory's first sample sets the orientation and the
  /// latitude; a kinematic one must start at them (load_trajectory builds it so).
  std::optional<Trajectory> trajectory;

  /// A valid budget request (BudgetRequest::IsValid), a rotation, times finite and above 0 in range,
  /// the output interval and the step no longer than the duration; `why` names the field
  /// (NavigateOptions.duration_s, ...). run_navigation calls it first.
  bool IsValid(std::string* why) const;
};

/// The navigation error's one-sigmas at one time.
struct NavigationPoint {
  /// Time from the start of navigation (s).
  double t_s = 0.0;
  /// Position one-sigma north, east and down (m).
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  /// The root sum of squares of north and east (m).
  double horizontal_m = 0.0;
  /// The radius of the circle that holds the horizontal error with probability 0.5 (m).
  double cep50_m = 0.0;
  /// Velocity one-sigma north, east and down (m/s).
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();
  /// Attitude-error one-sigma about north, east and down (rad).
  Eigen::Vector3d attitude_ned_rad = Eigen::Vector3d::Zero();
  /// Roll, pitch and heading error one-sigmas (rad); none where the body's pitch is +-90 deg.
  std::optional<AttitudeAngles> attitude;
};

/// One source's share of the final horizontal position variance.
struct NavigationContributor {
  /// A coefficient ("accelerometer1.bias"), an autocollimator angle, or a noise source.
  std::string name;
  /// Its part of var(north) + var(east) at the end (m^2); signed where correlations make it so.
  double variance_m2 = 0.0;
  /// variance_m2 over the total.
  double share = 0.0;
};

/// The navigation error over time, its sources and the alignment it started from.
struct NavigationResult {
  /// The options it was computed with.
  NavigateOptions options;
  /// The alignment's budget (the initial attitude's source).
  BudgetResult alignment;
  /// The one-sigmas at each output time, from 0 to the duration.
  std::vector<NavigationPoint> points;
  /// The horizontal one-sigma at the end over the duration (m/s): the mean drift rate.
  double drift_rate_m_s = 0.0;
  /// The contributors to the final horizontal variance, largest magnitude first.
  std::vector<NavigationContributor> contributors;
  /// The final north and east position errors per unit of each calibration input (2 x inputs, m per SI;
  /// the inputs of alignment_error_inputs: the coefficients in flat order, then the autocollimator's
  /// angles): the coefficients' part of the final position is this times their errors (with the
  /// correlated start, through the alignment too). isu allocate's navigation targets are linear in it.
  Eigen::MatrixXd final_position_per_input;
  /// What the two parts of each entry of final_position_per_input (the initial attitude's, through the
  /// alignment, and the sensor errors') add up to in magnitude (m per SI), before they cancel. An entry
  /// far below its magnitude here is a cancellation (at rest the alignment absorbs the east gyro's and
  /// the level accelerometers' biases), its value rounding: isu allocate treats it as zero. At rest
  /// only (the equilibrium it is for); empty along a trajectory, whose propagation it would slow.
  Eigen::MatrixXd final_position_uncancelled;
  /// What the model assumed and left out, in words.
  std::vector<std::string> notes;
};

/// The navigation error of `options`. Throws InputError for invalid options, GeometryError where the
/// alignment method is singular.
NavigationResult run_navigation(const NavigateOptions& options);

/// The radius of the circle about the origin holding probability 0.5 of a zero-mean Gaussian with
/// covariance `horizontal` (2 x 2, m^2): exact, by quadrature over the angle and bisection.
double circular_error_probable(const Eigen::Matrix2d& horizontal);

/// The Schuler period 2 pi sqrt(R / g) (s) at `earth` (R the geometric mean of the WGS-84 radii).
double schuler_period_s(const Earth& earth);

}  // namespace isu
