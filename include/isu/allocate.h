#pragma once
/// \file
/// \brief Requirements in, allowable one-sigmas out: the source's own trade, its allocation half (issue 36).
///
/// isu::allocate finds the largest allowable one-sigma of every Chart 6-1 coefficient, the
/// autocollimator's angles and, with a data time, each instrument kind's quantization and noise, that
/// together meet every alignment requirement (AllocationTarget: a one-sigma measure of a case and
/// method), maximising sum_i w_i log sigma_i. The targets' variances are linear in the terms' variances
/// through the budget's exact sensitivities, so the problem is convex; NLopt solves it, and the result
/// carries the KKT residuals and the allowable spec (AllocationResult::spec) that isu budget reads back.
/// docs/allocation.md has the equations; isu::allocation_to_json gives isu.allocation/1.
///
/// Units: SI in the structs, display units in AllocatedTerm (its `unit`).
///
/// Errors: isu::InputError (AllocateOptions::IsValid names the field; a target below what no allocated
/// term can lower names the target and that floor), isu::GeometryError.
///
/// \code
/// isu::AllocateOptions o;                                    // Chart 6-10 baseline, latitude 45 deg
/// o.targets = isu::parse_allocation_targets("all.gyrocompass.azimuth=1mrad", o.budget.earth.latitude_rad, "target");
/// const isu::AllocationResult r = isu::allocate(o);
/// const double gyro1_bias_deg_h = r.terms[0].allowed;          // the allowable one-sigma, deg/h
/// \endcode
#include "allocate/allocation.h"
#include "isu/budget.h"
