#pragma once
/// \file
/// \brief Multi-position calibration (Section 2.1), with or without a rate table, and plan design.
///
/// - With a table: a plan (isu::load_calibration_plan, isu.plan/1) and its readings
///   (isu::load_readings, or isu::simulate_readings from a truth instrument) solved for the 60
///   Chart 6-1 coefficients by Ceres (isu::calibrate; the solver module isu_solver.so is loaded on
///   the first solve, found beside libisu.so). The result holds every estimate, its one-sigma and
///   the covariance (display units: deg/h, deg/h/g, rad, …), and the chi-square of the residuals.
/// - Without a table: a raw IMU log's static intervals and turns (isu::calibrate_without_table,
///   after Tedaldi, Pretto & Menegatti), with the covariance of both triads.
/// - Plan design: the shortest plan that meets target one-sigmas (isu::design_plan) and its
///   document (isu::plan_design_report_json, isu.plan-design/1).
///
/// Errors: isu::InputError; isu::GeometryError for an unobservable plan (UnobservableError) or a
/// solve that did not converge (NotConvergedError).
///
/// \code
/// const std::string plan = isu::cases_dir("plans") + "/standard-24-with-rotations.json";
/// const isu::CalibrationReadings readings = isu::simulate_readings(isu::load_calibration_plan(plan),
///     isu::default_instrument_spec(), isu::example_truth(), isu::SimulationOptions{});
/// isu::SolveOptions options;
/// options.quantization = readings.quantized;
/// const isu::CalibrationResult r = isu::calibrate(readings, options);   // r.estimate, r.one_sigma, r.covariance
/// \endcode
#include "calibration/calibration_data.h"
#include "calibration/calibration_simulation.h"
#include "calibration/calibration_solve.h"
#include "calibration/noise_option.h"
#include "calibration/plan_design.h"
#include "calibration/plan_design_report.h"
#include "calibration/tableless_calibration.h"
#include "calibration/tableless_json.h"
#include "calibration/tableless_spec.h"
#include "isu/instrument.h"
#include "models/cases_dir.h"
#include "models/json_fields.h"
