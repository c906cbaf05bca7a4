// The targets of a plan design: coefficient one-sigmas and alignment-budget one-sigmas, each as
// the matrix W of tr(Wᵀ Σ W) <= sigma² (plan_design.h).
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "budget/budget.h"
#include "calibration/plan_design.h"
#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/instrument_terms.h"
#include "models/orientation.h"
#include "models/units.h"

namespace isu {
namespace {

std::pair<std::string, std::string> split_assignment(const std::string& text, const std::string& field, const char* example) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw InputError(field, "\"" + excerpt(text) + "\" is not NAME=VALUE; allowed: e.g. " + example);
  return {text.substr(0, eq), text.substr(eq + 1)};
}

}  // namespace

DesignTarget coefficient_target(int i, double sigma) {
  DesignTarget t;
  t.name = coefficient_name(i);
  t.W = Eigen::MatrixXd::Zero(kCoefficientCount, 1);
  t.W(i, 0) = 1.0;
  t.sigma = sigma;
  t.unit = coefficient_info(i).display_unit;
  return t;
}

std::vector<DesignTarget> parse_coefficient_targets(const std::string& text, const std::string& field) {
  const auto [name, value] = split_assignment(text, field, "gyro.bias=0.01deg/h, accelerometer2.scale_factor=20ppm");
  // "gyro.bias" (every gyro), "gyro2.bias" (one), or a fine name "gyro.unbalance_I".
  const auto dot = name.find('.');
  const std::string who = dot == std::string::npos ? name : name.substr(0, dot);
  const std::string term = dot == std::string::npos ? "" : name.substr(dot + 1);
  std::vector<int> indices;
  for (int i = 0; i < kCoefficientCount; ++i) {
    const std::string full = coefficient_name(i);  // "gyro2.bias"
    const std::string kind = i < gyro_index(3, 0) ? "gyro" : "accelerometer";
    const std::string instrument = full.substr(0, full.find('.'));
    const TermInfo& info = coefficient_info(i);
    if (who != kind && who != instrument) continue;
    if (term == info.name || term == info.group) indices.push_back(i);
  }
  if (indices.empty())
    throw InputError(field, "\"" + excerpt(name) + "\" names no coefficient; allowed: KIND[N].TERM or KIND[N].GROUP, e.g. gyro.bias, "
                            "gyro2.unbalance_I, accelerometer.scale_factor (isu help design-plan lists the terms)");
  const TermInfo& info = coefficient_info(indices.front());
  const double sigma = parse_quantity(value, info.dimension, field, info.examples) / info.display_unit_si;
  if (!(sigma > 0.0) || !std::isfinite(sigma))
    throw InputError(field, "\"" + excerpt(value) + "\" is not allowed; allowed: a one-sigma above 0, e.g. " + std::string(info.examples));
  std::vector<DesignTarget> out;
  for (const int i : indices) {
    DesignTarget t = coefficient_target(i, sigma);
    t.text = text;
    t.field = field;
    out.push_back(t);
  }
  return out;
}

std::vector<DesignTarget> weak_parameter_targets(const std::string& path, const std::string& field) {
  const nlohmann::json j = read_json_file(path, field);
  const JsonObject root(j, path);
  if (!root.has("schema") || root.raw("schema") != "isu.calibration/1" || !root.has("weakly_determined"))
    throw InputError(field, "\"" + excerpt(path) + "\" is not the isu.calibration/1 of isu calibrate --log (no weakly_determined); allowed: "
                            "the --out of a table-less calibration");
  std::vector<DesignTarget> out;
  for (const char* list : {"weakly_determined", "held_at_prior"}) {
    if (!root.has(list)) continue;
    const nlohmann::json& entries = root.raw(list);
    if (!entries.is_array()) throw InputError(root.path(list), "not an array; allowed: the entries isu calibrate --log writes");
    for (std::size_t k = 0; k < entries.size(); ++k) {
      const JsonObject e(entries[k], root.path(list) + "[" + std::to_string(k) + "]");
      if (!e.has("design_target"))
        throw InputError(e.path("design_target"), "missing; allowed: a calibration whose spec's mounting puts instrument k along B_k "
                                                  "(isu calibrate --log names each weak parameter's coefficient then)");
      for (DesignTarget& t : parse_coefficient_targets(e.get_string("design_target"), e.path("design_target"))) {
        t.field = field;
        out.push_back(t);
      }
    }
  }
  if (out.empty())
    throw InputError(field, "\"" + excerpt(path) + "\" names no weakly determined or held parameter (the log determined every one); "
                            "allowed: a calibration that lists some, or --target");
  return out;
}

DesignTarget parse_budget_design_target(const std::string& text, const InstrumentSpec& spec, const Earth& earth,
                                        const std::string& field) {
  const auto [name, value] = split_assignment(text, field, "case2.gyrocompass.azimuth=20arcsec");
  const auto d1 = name.find('.'), d2 = name.find('.', d1 == std::string::npos ? d1 : d1 + 1);
  if (d1 == std::string::npos || d2 == std::string::npos)
    throw InputError(field, "\"" + excerpt(name) + "\" is not CASE.METHOD.MEASURE; allowed: e.g. case2.gyrocompass.azimuth, case1.level.up");
  BudgetRequest request;
  request.spec = spec;
  request.earth = earth;
  const std::vector<Orientation> orientation =
      parse_orientation_arguments({name.substr(0, d1)}, earth.latitude_rad, field + " (orientation)");
  const Method method = parse_method(name.substr(d1 + 1, d2 - d1 - 1), field + " (method)");
  if (method == Method::kMirror)
    throw InputError(field, "mirror alignment has no calibration part to design for; allowed: level, gyrocompass");
  const ErrorMeasure measure = parse_measure(name.substr(d2 + 1), field + " (measure)");
  const double sigma = parse_quantity(value, dim::kAngle, field, "20 arcsec, 0.1 mrad");
  if (!(sigma > 0.0)) throw InputError(field, "\"" + excerpt(value) + "\" is not allowed; allowed: an angle above 0, e.g. 20 arcsec");
  const BudgetResult r = run_budget_case(request, orientation.front(), method);
  // The gradient of every dT·Tᵀ element with respect to the coefficients in display units.
  const Eigen::MatrixXd G = r.sensitivity.J_dTTt_dx.leftCols(6) * r.components.J_x_dcoef;
  std::vector<std::pair<int, int>> elements;
  switch (measure) {
    case ErrorMeasure::kAzimuth: elements = {{1, 2}}; break;
    case ErrorMeasure::kLevel:
    case ErrorMeasure::kUp: elements = {{0, 1}, {0, 2}}; break;
    case ErrorMeasure::kEast: elements = {{1, 0}, {1, 2}}; break;
    case ErrorMeasure::kNorth: elements = {{2, 0}, {2, 1}}; break;
    case ErrorMeasure::kTotal: elements = {{0, 1}, {0, 2}, {1, 2}}; break;
  }
  DesignTarget t;
  t.name = name;
  t.text = text;
  t.field = field;
  t.W = Eigen::MatrixXd::Zero(kCoefficientCount, Eigen::Index(elements.size()));
  for (std::size_t e = 0; e < elements.size(); ++e)
    for (int i = 0; i < kCoefficientCount; ++i)
      t.W(i, Eigen::Index(e)) = G(3 * elements[e].first + elements[e].second, i) * coefficient_info(i).display_unit_si;
  t.sigma = sigma;
  t.unit = "arcsec";
  t.unit_si = unit::kArcsec;
  t.orientation = orientation.front();
  t.method = method;
  t.measure = measure;
  return t;
}

std::optional<AlignmentParts> alignment_parts(const DesignTarget& t, double designed_rad, const InstrumentSpec& spec, const Earth& earth,
                                              const CaltimeSpectra& laboratory, double data_time_s) {
  if (!t.orientation) return std::nullopt;
  BudgetRequest req;
  req.spec = spec;
  req.earth = earth;
  req.dt_s = data_time_s;
  req.spectra = laboratory;
  if (std::string why; !req.IsValid(&why)) throw InputError("--alignment-time", why);
  const BudgetResult b = run_budget_case(req, *t.orientation, t.method);
  if (!b.noise || !b.quantization_one_sigma) return std::nullopt;
  AlignmentParts p;
  p.noise_rad = measure_value(*b.noise, t.measure);
  p.quantization_rad = measure_value(*b.quantization_one_sigma, t.measure);
  p.combined_rad = std::sqrt(designed_rad * designed_rad + p.noise_rad * p.noise_rad + p.quantization_rad * p.quantization_rad);
  return p;
}

void set_candidate_kinds(const std::string& text, const std::string& field, CandidateOptions& c) {
  if (text.empty()) throw InputError(field, "\"\" is not allowed; allowed: axes, diagonals, rotations, none (comma-separated)");
  c.axes = c.diagonals = c.rotations = false;
  std::stringstream in(text);
  for (std::string kind; std::getline(in, kind, ',');) {
    if (kind == "axes") c.axes = true;
    else if (kind == "diagonals") c.diagonals = true;
    else if (kind == "rotations") c.rotations = true;
    else if (kind != "none")
      throw InputError(field, "\"" + excerpt(kind) + "\" is not allowed; allowed: axes, diagonals, rotations, none (comma-separated)");
  }
}

}  // namespace isu
