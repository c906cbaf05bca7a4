#pragma once
/// \file
/// \brief What the calibration costs in navigation: the free-inertial error after alignment (issue 33).
///
/// isu::run_navigation propagates the navigation error of the aligned system at rest at its alignment
/// site (phi-angle equations in north-east-down, the Schuler loop, earth-rate couplings, the vertical
/// channel free, left out or baro-damped; Van Loan's exact discretisation). The sensor errors are the
/// spec's coefficients' calibration errors, acting as they act on the alignment, and its datasheet
/// noise; the initial attitude error is the alignment budget's own function of the same coefficient
/// errors (NavigateOptions::initial), so their correlation is exact. The result holds the one-sigmas
/// over time, CEP50, the drift rate and each source's share of the final horizontal variance;
/// isu::navigation_to_json gives isu.navigate/1 (docs/navigation.md).
///
/// Units: SI in the structs (m, m/s, rad, s).
///
/// Errors: isu::InputError (NavigateOptions::IsValid names the field), isu::GeometryError (the
/// alignment method singular at that orientation or latitude).
///
/// \code
/// isu::NavigateOptions o;                       // Chart 6-10 instrument, case 1, gyrocompass, 45 deg
/// o.duration_s = 3600.0;
/// const isu::NavigationResult r = isu::run_navigation(o);
/// const double after_one_hour_m = r.points.back().horizontal_m;
/// \endcode
#include "isu/budget.h"
#include "navigate/navigation.h"
#include "navigate/navigation_json.h"
