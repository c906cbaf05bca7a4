#pragma once
/// \file
/// \brief Requirements in, allowable one-sigmas out, and the cheapest hardware: the source's own trade (issue 36).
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
///
/// The trade (isu::run_trade, allocate/trade.h): every combination of a catalogue's candidate gyros,
/// accelerometers and laboratories (isu::load_catalogue, isu.catalogue/1), each judged by the
/// allocation with its hardware held, a designed calibration plan, the budget's time to target and
/// the costs; the cheapest (TradeResult::best) and the front of cost against the binding floor.
///
/// \code
/// isu::TradeOptions t;
/// t.targets = isu::parse_allocation_targets("all.gyrocompass.azimuth=3mrad", t.budget.earth.latitude_rad, "target");
/// t.catalogue = isu::load_catalogue("cases/trade/three-by-three-by-two.json");
/// const isu::TradeResult trade = isu::run_trade(t);
/// if (trade.best) { const double cost = trade.rows[*trade.best].total_cost; }
/// \endcode
#include "allocate/allocation.h"
#include "allocate/trade.h"
#include "isu/budget.h"
