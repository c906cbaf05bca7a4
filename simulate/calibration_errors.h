#pragma once
// Optional calibration errors in the simulation: the coefficient errors of an instrument
// spec (its one-sigmas and correlations) mapped to errors of the body components of g and
// w_E (m/s^2, rad/s) at the nominal orientation, through the Chart 6-1 preprocessing
// (budget/component_estimate.h). Linear in the coefficient errors: the exact first-order
// sensitivity of the budget engine (component_sensitivity, autodiff); constant over an alignment.
#include <Eigen/Core>

#include "models/earth.h"
#include "models/instrument_spec.h"

namespace isu {

// Rows: d(g.B1..3) in m/s^2, d(w.B1..3) in rad/s; columns: the kCoefficientCount coefficients.
Eigen::Matrix<double, 6, Eigen::Dynamic> component_error_jacobian(const InstrumentSpec& spec, const Mat3& T0,
                                                                  const Earth& earth);
Eigen::Matrix<double, 6, 6> component_error_covariance(const InstrumentSpec& spec, const Mat3& T0, const Earth& earth);
// A square root L of that covariance (L L^t = covariance), for sampling.
Eigen::Matrix<double, 6, 6> component_error_sqrt(const InstrumentSpec& spec, const Mat3& T0, const Earth& earth);

}  // namespace isu
