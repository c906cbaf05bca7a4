// The calibration's options, its chi-square warning and its JSON; the solve itself is in the solver
// module (solver/ceres_calibrate.cc), loaded on the first calibrate() by calibration/solver_module.cc,
// so that a command that does not solve does not load Ceres and its 27 shared libraries.
#include "calibration/calibration_solve.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "calibration/solver_module.h"
#include "models/input_error.h"
#include "models/units.h"
#include "models/version.h"

namespace isu {

bool SolveOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& field, const std::string& value, const char* allowed) {
    if (why) *why = "SolveOptions." + field + ": " + value + " is not allowed; allowed: " + allowed;
    return false;
  };
  if (max_iterations < 1 || max_iterations > 10000) return fail("max_iterations", std::to_string(max_iterations), "1 to 10000");
  for (const auto& [name, v] : {std::pair<const char*, double>{"function_tolerance", function_tolerance},
                                {"gradient_tolerance", gradient_tolerance}, {"parameter_tolerance", parameter_tolerance}})
    if (!(v > 0.0 && v < 1.0)) return fail(name, std::to_string(v), "above 0 and below 1");
  if (threads < 1 || threads > 1024) return fail("threads", std::to_string(threads), "1 to 1024");
  return true;
}

CalibrationResult calibrate(const CalibrationReadings& readings, const SolveOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw InputError("", why);
  return solver_module().calibrate(readings, options);
}

std::string chi2_warning(double chi2, int dof) {
  if (dof <= 0) return "";
  const double sd = std::sqrt(2.0 * dof), limit = dof + 5.0 * sd;
  if (!(chi2 > limit)) return "";
  return "the chi-square " + format_number(chi2, 4) + " of the residuals is far beyond its expectation " + std::to_string(dof) +
         " +- " + format_number(sd, 3) + " (" + std::to_string(dof) + " degrees of freedom; above " + format_number(limit, 4) +
         " is warned of): the readings do not fit their plan, instrument and noise model; check that they belong together";
}

namespace {
std::string precise(double v) { return format_number(v, 15); }
}  // namespace

nlohmann::json readings_noise_json(const CalibrationReadings& rd) {
  nlohmann::json j = {{"model", noise_model_name(rd.noise)}};
  bool from_data = !rd.positions.empty();
  for (const auto& p : rd.positions) from_data = from_data && p.gyro_sigma_counts && p.accel_sigma_counts;
  std::string d;
  switch (rd.noise) {
    case NoiseModel::kNone: d = "none: quantization only"; break;
    case NoiseModel::kSource: d = "the source's (Appendix A)"; break;
    case NoiseModel::kSpectra: d = "the readings' spectra"; break;
    case NoiseModel::kSpec: d = "the spec's own noise terms, in " + laboratory_description(rd.laboratory); break;
  }
  if (rd.noise == NoiseModel::kSpec) j["laboratory"] = rd.laboratory;
  if (from_data) d = "each reading's own, measured from its samples";
  j["description"] = d;
  // The count error the weights assume: its average over instruments. For one instrument without
  // noise, a count read from a random phase errs with variance f (1 - f), f the fractional part of
  // its true count, which the solve cannot know to better than its own prediction (docs/calibration.md).
  j["quantization"] = !rd.quantized ? std::string("counts not quantized")
                                    : "whole-pulse gyro counts from a random phase: error variance 1/6 count^2, the average over "
                                      "instruments (for one instrument without noise f(1 - f), f its fractional count: 0 to 1/4)";
  return j;
}

double prior_one_sigma(const CalibrationReadings& rd, int i, const InstrumentSpec* prior) {
  return (prior ? prior->one_sigma[i] : rd.instrument.one_sigma[i]) / coefficient_info(i).display_unit_si;
}

nlohmann::json calibrated_spec_json(const CalibrationReadings& rd, const CalibrationResult& res, const InstrumentSpec* prior) {
  nlohmann::json spec = spec_to_json(rd.instrument);
  spec["isu_version"] = isu_version();
  spec["name"] = "calibrated from " + rd.plan.name;
  for (InstrumentKind kind : {InstrumentKind::kGyro, InstrumentKind::kAccelerometer}) {
    auto& instruments = spec[kind_name(kind)]["instruments"];
    for (int k = 0; k < 3; ++k) {
      nlohmann::json nominal, sigma;
      for (int t = 0; t < term_count(kind); ++t) {
        const int i = kind == InstrumentKind::kGyro ? gyro_index(k, t) : accel_index(k, t);
        const TermInfo& info = coefficient_info(i);
        const std::string u = std::string(info.display_unit) == "1" ? "" : std::string(" ") + info.display_unit;
        nominal[info.name] = precise(res.estimate[i]) + u;
        sigma[info.name] = precise(res.held[std::size_t(i)] ? prior_one_sigma(rd, i, prior) : res.one_sigma[i]) + u;
      }
      instruments[std::size_t(k)]["nominal"] = nominal;
      instruments[std::size_t(k)]["one_sigma"] = sigma;
      instruments[std::size_t(k)].erase("bound");
    }
  }
  nlohmann::json corr = nlohmann::json::array();
  for (int a = 0; a < kCoefficientCount; ++a)
    for (int b = a + 1; b < kCoefficientCount; ++b) {
      const double d = res.one_sigma[a] * res.one_sigma[b];
      if (d <= 0.0) continue;
      const double rho = std::clamp(res.covariance(a, b) / d, -1.0, 1.0);
      if (std::abs(rho) >= 1e-3) corr.push_back({{"a", coefficient_name(a)}, {"b", coefficient_name(b)}, {"rho", rho}});
    }
  spec["correlations"] = corr;
  nlohmann::json held = nlohmann::json::array();
  for (int i = 0; i < kCoefficientCount; ++i)
    if (res.held[std::size_t(i)]) held.push_back(coefficient_name(i));
  if (held.empty()) spec.erase("held");
  else spec["held"] = held;
  return spec;
}

nlohmann::json calibration_to_json(const CalibrationReadings& rd, const CalibrationResult& res, const InstrumentSpec* prior) {
  nlohmann::json j;
  j["schema"] = "isu.calibration/1";
  j["isu_version"] = isu_version();
  j["plan"] = rd.plan.name;
  j["noise"] = readings_noise_json(rd);
  nlohmann::json params = nlohmann::json::array();
  for (int i = 0; i < kCoefficientCount; ++i) {
    nlohmann::json p = {{"name", coefficient_name(i)}, {"unit", coefficient_info(i).display_unit},
                        {"estimate", res.estimate[i]}, {"one_sigma", res.one_sigma[i]}, {"held", bool(res.held[std::size_t(i)])}};
    if (res.held[std::size_t(i)]) {
      p["held_because"] = res.held_reason[std::size_t(i)];
      p["prior_one_sigma"] = prior_one_sigma(rd, i, prior);  // what the calibrated spec carries for it
    }
    if (rd.truth) p["truth"] = (*rd.truth)[i];
    params.push_back(p);
  }
  j["parameters"] = params;
  nlohmann::json cov = nlohmann::json::array();
  for (int a = 0; a < kCoefficientCount; ++a) {
    nlohmann::json row = nlohmann::json::array();
    for (int b = 0; b < kCoefficientCount; ++b) row.push_back(res.covariance(a, b));
    cov.push_back(row);
  }
  j["covariance"] = cov;
  nlohmann::json resid = nlohmann::json::array();
  for (const auto& e : res.residuals)
    resid.push_back({{"position", e.position}, {"sensor", e.sensor}, {"residual_counts", e.residual_counts}, {"normalized", e.normalized}});
  j["residuals"] = resid;
  j["chi2"] = res.chi2;
  j["residual_count"] = res.residual_count;
  j["degrees_of_freedom"] = res.degrees_of_freedom;
  j["warnings"] = res.warnings;
  j["solver"] = res.solver_report;
  j["solver_termination"] = res.termination;
  j["solver_iterations"] = res.iterations;
  j["spec"] = calibrated_spec_json(rd, res, prior);
  return j;
}

}  // namespace isu
