#pragma once
/// \file
/// The noise part of the alignment budget (docs/equations.md, "Noise part"): the error of each
/// averaged sensor output over the data time dt, through the same exact integrals caltime uses
/// (Appendix A, Equations A-1..A-6), propagated as independent one-sigma inputs:
///   gyroK.noise, accelerometerK.noise   the instrument's own noise (the spec's datasheet terms, or the
///                                       spectra file's gyro_noise / accelerometer_noise)
///   laboratory.tilt_E, .tilt_N          the pier's tilt about east and north, each with P_theta
///                                       (after the bubble model): accelerometer k reads g phi.(u_k x U),
///                                       gyro k reads phi.(u_k x w_E)
///   laboratory.tilt_rate_E, _N          its rate, (2 pi f)^2 P_theta (a bubble level does not remove it),
///                                       read by gyro k as its component along u_k
///   laboratory.vibration_U, _E, _N      the environment acceleration P_ae along each earth axis, read by
///                                       accelerometer k as its component along u_k
/// u_k is sensor k's input axis in earth components. The laboratory's motion is noise on the outputs
/// about the pier's mean attitude, as in Appendix A; for vertical and horizontal axes these are the
/// caltime terms (Section 2.2's sin(theta0) factors).
#include <array>
#include <vector>

#include "budget/propagation.h"

namespace isu {

struct BudgetRequest;
struct BudgetResult;

/// The variances of the averages over dt (SI): each sensor's own noise, and the laboratory's tilt
/// (rad^2), tilt rate ((rad/s)^2) and vibration ((m/s^2)^2) per axis. They do not depend on the
/// orientation, so one set serves every case.
struct NoiseVariances {
  std::array<double, 6> sensor{};  ///< Each sensor's own noise: gyros 1..3 ((rad/s)^2), accelerometers 1..3 ((m/s^2)^2).
  ///@{
  /// The laboratory's tilt, tilt rate and vibration, per axis.
  double tilt = 0.0, tilt_rate = 0.0, vibration = 0.0;
  ///@}
};
/// The variances at data time `dt_s` (s) for `request`'s instrument and laboratory.
NoiseVariances noise_variances(const BudgetRequest& request, double dt_s);

/// The independent inputs of the noise block of one case (none for mirror alignment; no gyro for level).
std::vector<PropagationInput> noise_inputs(const BudgetRequest& request, const BudgetResult& result, const NoiseVariances& v);

}  // namespace isu
