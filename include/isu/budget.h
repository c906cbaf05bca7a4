#pragma once
/// \file
/// \brief The alignment error budget (Sections 3, 4 and 6 of the source).
///
/// For each orientation and alignment method (level, gyrocompass, mirror: isu::Method), the exact
/// linearised sensitivities of the alignment matrix T to the instruments' component errors (dT and
/// dT·Tᵀ, Charts 6-3 to 6-6), the calibration-error budget as one-sigma and worst case (Charts 6-7 to
/// 6-12: cone angles about up, east and north, azimuth, total rotation, each coefficient's share),
/// and with a data time (BudgetRequest::dt_s) the readout quantization and noise parts.
///
/// Units: SI in the structs (rad, s); budget_to_json gives the isu.budget/1 document with arcsec
/// beside rad (docs/budget-json.md).
///
/// Errors: isu::InputError (BudgetRequest::IsValid names the field), isu::GeometryError (a method
/// singular at that orientation or latitude).
///
/// \code
/// isu::BudgetRequest request;                       // Chart 6-10 instrument, latitude 45°
/// isu::apply_override(request.spec, "gyro.bias=0.1 deg/h");
/// const isu::BudgetResult r =
///     isu::run_budget_case(request, isu::nominal_case(1, request.earth.latitude_rad), isu::Method::kGyrocompass);
/// const double east_arcsec = r.one_sigma.cone.east / isu::unit::kArcsec;   // 3505.84
/// \endcode
#include "budget/budget.h"
#include "budget/budget_json.h"
#include "isu/instrument.h"
