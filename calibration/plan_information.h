#pragma once
// The information a calibration plan's readings carry about the coefficients (issue 18): for
// each position, the Jacobian of its six readings (three gyro pulse counts, three accelerometer
// string differences) with respect to the 60 flat coefficients in display units, each row
// whitened by the reading's one-sigma (quantization and the noise model, as the Ceres solve
// whitens: calibration_simulation.h's reading_sigmas). Differentiated exactly (ceres::Jet on
// the same templated readout models the solve and the readings generator use), at the spec's
// nominal coefficients: the readout model is linear in all but the products of scale factor
// and the other terms, which move the Jacobian by their own relative size (1e-4 and below).
//
// The Fisher information of a plan is the sum over positions of JᵀJ; its inverse over the
// estimated coefficients is the covariance the solve reports (docs/plan-design.md).
#include <vector>

#include <Eigen/Core>

#include "calibration/calibration_plan.h"
#include "caltime/caltime.h"
#include "models/instrument_spec.h"
#include "models/instrument_terms.h"

namespace isu {

using ReadingJacobian = Eigen::Matrix<double, 6, kCoefficientCount>;  // rows: gyro 1..3, accelerometer 1..3

struct NoiseSigmaMemo;
// `noise`: the readings' noise spectra, or nullptr for none. `memo` (optional) shares the noise
// integrals between positions of one plan, instrument and noise model.
ReadingJacobian position_jacobian(const CalibrationPlan& plan, const PlanPosition& p, const InstrumentSpec& inst,
                                  const CaltimeSpectra* noise, bool quantization, NoiseSigmaMemo* memo = nullptr);

// Which coefficients a plan estimates (its "estimate" groups; all when it names none).
std::vector<bool> estimated_coefficients(const CalibrationPlan& plan);

// The predicted covariance (display units) of the coefficients a plan estimates: the inverse of
// its information over those; rows and columns of the others are zero. A plan whose information
// is singular over them is a GeometryError naming the coefficients; or, with `held_unobservable`,
// those are held (as calibrate --hold-unobservable holds them) and listed there.
Eigen::MatrixXd predicted_covariance(const CalibrationPlan& plan, const InstrumentSpec& inst, const CaltimeSpectra* noise,
                                     bool quantization, std::vector<int>* held_unobservable = nullptr);

// The coefficients (flat indices, among `estimated`) that an information matrix does not observe:
// no information at all, or a share above 0.1 of its null space (the solve's test).
std::vector<int> unobserved_coefficients(const Eigen::MatrixXd& information, const std::vector<bool>& estimated);

}  // namespace isu
