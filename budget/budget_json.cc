#include "budget/budget_json.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <nlohmann/json.hpp>

#include "models/json_writer.h"
#include "models/units.h"
#include "models/version.h"

namespace isu {
namespace {

nlohmann::json mat(const Mat3& m) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) j.push_back({m(i, 0), m(i, 1), m(i, 2)});
  return j;
}

// The request's inputs: small, built as a tree (the spec's own writer gives one).
nlohmann::json budget_inputs_to_json(const BudgetRequest& req) {
  nlohmann::json inputs;
  inputs["spec"] = spec_to_json(req.spec);
  inputs["latitude_deg"] = req.earth.latitude_rad / unit::kDeg;
  inputs["gravity_m_s2"] = req.earth.gravity_m_s2;
  inputs["earth_rate_deg_h"] = req.earth.earth_rate_rad_s / unit::kDegPerHour;
  inputs["aids"] = aids_to_string(req.aids);
  inputs["laboratory"] = req.laboratory;
  inputs["autocollimator"] = {{"azimuth_one_sigma_arcsec", req.spec.autocollimator_azimuth_sigma_rad / unit::kArcsec},
                              {"rule", "level alignment's azimuth is the autocollimator's: no data time changes it"}};
  if (req.dt_s) {
    inputs["dt_min"] = *req.dt_s / unit::kMinute;
    nlohmann::json noise;
    for (int k = 0; k < 6; ++k) {
      const bool gyro = k < 3;
      const bool own = req.spec.has_instrument_noise(gyro ? InstrumentKind::kGyro : InstrumentKind::kAccelerometer);
      const Spectrum& file = gyro ? req.spectra.gyro_noise : req.spectra.accelerometer_noise;
      noise[std::string(gyro ? "gyro" : "accelerometer") + std::to_string(k % 3 + 1)] =
          own ? std::string("the spec's datasheet terms") : (file.empty() ? std::string("none") : file.name);
    }
    inputs["noise"] = {{"instruments", noise},
                       {"angular_displacement", req.spectra.angular_displacement.name},
                       {"environment_acceleration", req.spectra.environment_acceleration.name},
                       {"bubble", bubble_name(req.bubble)},
                       {"sensor_dynamics", req.spectra.sensor_dynamics},
                       {"rule", "noise: the one-sigma of each averaged output over dt (caltime's integrals); quantization one-sigma: "
                                "each readout error uniform within its bound (bound / sqrt(3)); combined: the root sum of squares "
                                "of calibration, quantization and noise, element by element"}};
  }
  if (const auto held = req.spec.held_names(); !held.empty())
    inputs["held"] = {{"rule", "held at the prior value by the calibration, not estimated; the one-sigma is the prior's"},
                      {"coefficients", held}};
  nlohmann::json methods = nlohmann::json::array(), orientations = nlohmann::json::array();
  for (Method m : req.methods) methods.push_back(method_name(m));
  for (const auto& o : req.orientations)
    orientations.push_back({{"name", o.name}, {"T", mat(o.T_earth_from_body)}, {"description", orientation_description(o)}});
  inputs["methods"] = methods;
  inputs["orientations"] = orientations;
  const auto defaulted = req.spec.defaulted_bounds();
  inputs["bound_defaults"] = {{"rule", "a coefficient with no bound in the spec uses 3 x its one-sigma"},
                              {"coefficients", defaulted}};
  inputs["conventions"] = {
      {"T", "T maps body to earth components; rows U, E, N"},
      {"sensitivity_rows", "row 3i+j is element (i, j), 0-based, row-major"},
      {"error", "component error = estimate - truth; coefficient error = calibrated - true"},
      {"one_sigma", "root of the expected square; cone angles and total rotation are rms values"},
      {"worst_case", "sum of |sensitivity| x bound; cone angles and total rotation from the element bounds"}};
  return inputs;
}

// The results are streamed (models/json_writer.h): each member in std::map order, so the text
// is what the tree's dump() would be. Every object below lists its keys in that order.

void write_mat(JsonWriter& w, const Mat3& m) {
  w.begin_array();
  for (int i = 0; i < 3; ++i) w.begin_array().number(m(i, 0)).number(m(i, 1)).number(m(i, 2)).end_array();
  w.end_array();
}

template <typename Vector>
void write_vec(JsonWriter& w, const Vector& v) {
  w.begin_array();
  for (int i = 0; i < int(v.size()); ++i) w.number(v[i]);
  w.end_array();
}

void write_rows(JsonWriter& w, const Jacobian9& J) {
  w.begin_array();
  for (int i = 0; i < J.rows(); ++i) {
    w.begin_array();
    for (int k = 0; k < J.cols(); ++k) w.number(J(i, k));
    w.end_array();
  }
  w.end_array();
}

void write_cone(JsonWriter& w, std::string_view key, const ConeAngles& c, double scale) {
  w.key(key).begin_object().field("east", c.east / scale).field("north", c.north / scale).field("up", c.up / scale).end_object();
}

// The attainable worst case beside the bound it refines, and the readout errors' signs at the
// vertex of the largest total rotation.
void write_attainable(JsonWriter& w, const AttainableWorstCase& a, const ErrorBlock& bound, const BudgetResult& r) {
  const double as = unit::kArcsec;
  auto ratio = [](double x, double y) { return y > 0.0 ? x / y : 1.0; };
  w.key("attainable").begin_object();
  w.field("azimuth_arcsec", a.azimuth / as).field("azimuth_rad", a.azimuth);
  w.key("bound_over_attainable")
      .begin_object()
      .field("east", ratio(bound.cone.east, a.cone.east))
      .field("north", ratio(bound.cone.north, a.cone.north))
      .field("total", ratio(bound.total, a.total))
      .field("up", ratio(bound.cone.up, a.cone.up))
      .end_object();
  write_cone(w, "cone_angles_arcsec", a.cone, as);
  write_cone(w, "cone_angles_rad", a.cone, 1.0);
  w.field("rule",
          "the largest value any set of readout errors within their bounds produces (every vertex of the box of errors); "
          "the block's cone angles and total rotation are upper bounds from per-element bounds");
  w.field("total_rotation_arcsec", a.total / as).field("total_rotation_rad", a.total);
  // Keys accelerometer1..3 then gyro1..3: the map order; the signs are stored gyros first.
  w.key("total_rotation_signs").begin_object();
  std::vector<std::pair<std::string, int>> signs;
  std::size_t i = 0;
  for (int k = 0; k < 6; ++k) {
    if (r.method == Method::kLevel && k < 3) continue;
    if (i < a.total_signs.size()) signs.emplace_back(std::string(k < 3 ? "gyro" : "accelerometer") + std::to_string(k % 3 + 1), a.total_signs[i++]);
  }
  std::sort(signs.begin(), signs.end());
  for (const auto& [name, sign] : signs) w.key(name).integer(sign);
  w.end_object();
  w.end_object();
}

// An error block; `components` (with the method) adds its component one-sigmas or bounds, and
// `attainable` the quantization's attainable worst case.
void write_block(JsonWriter& w, std::string_view key, const ErrorBlock& b, const ComponentErrors* components = nullptr,
                 Method method = Method::kLevel, const AttainableWorstCase* attainable = nullptr, const BudgetResult* r = nullptr) {
  const double as = unit::kArcsec;
  const double azimuth = measure_value(b, ErrorMeasure::kAzimuth);
  w.key(key).begin_object();
  if (attainable) write_attainable(w, *attainable, b, *r);
  w.field("azimuth_arcsec", azimuth / as).field("azimuth_rad", azimuth);
  if (components) {
    w.key("component_sigma").begin_object();
    w.key("g");
    write_vec(w, components->g);
    if (method == Method::kMirror) {
      w.key("mirror_rad");
      write_vec(w, components->mirror_rad);
    }
    w.key("w");
    write_vec(w, components->w);
    w.end_object();
  }
  write_cone(w, "cone_angles_arcsec", b.cone, as);
  write_cone(w, "cone_angles_rad", b.cone, 1.0);
  w.key("contributors").begin_array();
  for (const auto& s : b.contributors) {
    w.begin_object().field("name", s.name);
    w.key("share")
        .begin_object()
        .field("dTTt_12", s.dTTt_12)
        .field("dTTt_13", s.dTTt_13)
        .field("dTTt_23", s.dTTt_23)
        .field("east", s.east)
        .field("north", s.north)
        .field("total", s.total)
        .field("up", s.up)
        .end_object();
    w.field("size", s.display.text()).end_object();
  }
  w.end_array();
  if (b.correlation_share_total != 0.0) w.field("correlation_share_total", b.correlation_share_total);
  w.key("dT");
  write_mat(w, b.dT);
  w.key("dTTt");
  write_mat(w, b.dTTt);
  w.field("total_rotation_arcsec", b.total / as).field("total_rotation_rad", b.total);
  w.end_object();
}

void write_result(JsonWriter& w, const BudgetResult& r) {
  w.begin_object();
  w.key("T");
  write_mat(w, r.orientation.T_earth_from_body);
  {
    // Roll, pitch and heading (budget/attitude_errors.h): the orientation's angles and the
    // calibration part's errors of each; "defined": false where the pitch is ±90 deg.
    const AttitudeAngles a = attitude_angles(r.orientation.T_earth_from_body);
    auto angles = [&](const char* key, const AttitudeAngles& e) {
      w.key(key).begin_object().field("heading", e.heading / unit::kArcsec).field("pitch", e.pitch / unit::kArcsec)
          .field("roll", e.roll / unit::kArcsec).end_object();
    };
    w.key("attitude").begin_object();
    w.field("convention", "yaw (heading), pitch, roll (Z-Y-X) of B1 forward, B3 down from north-east-down");
    w.field("defined", r.attitude_one_sigma.has_value());
    w.key("nominal_deg").begin_object().field("heading", a.heading / unit::kDeg).field("pitch", a.pitch / unit::kDeg)
        .field("roll", a.roll / unit::kDeg).end_object();
    if (r.attitude_one_sigma) angles("one_sigma_arcsec", *r.attitude_one_sigma);
    if (r.attitude_worst_case) angles("worst_case_arcsec", *r.attitude_worst_case);
    w.end_object();
  }
  if (r.combined) write_block(w, "combined", *r.combined);
  w.field("latitude_deg", r.latitude_deg);
  const double lin = r.check.linear_total_rotation_rad, exact = r.check.exact_total_rotation_rad;
  w.key("linearization_check")
      .begin_object()
      .field("breaks_down", r.linearization_breaks_down())
      .field("dalpha_rad", r.check.dalpha_rad)
      .field("exact_total_rotation_rad", exact)
      .field("first_order_limit_rad", kFirstOrderLimitRad)
      .field("linear_total_rotation_rad", lin)
      .field("one_sigma_beyond_first_order", r.beyond_first_order())
      .field("relative_difference", std::max(lin, exact) > 0.0 ? std::abs(exact - lin) / std::max(lin, exact) : 0.0)
      .field("tolerance", kLinearizationTolerance)
      .key("x");
  write_vec(w, r.check.x);
  w.end_object();
  w.field("method", method_name(r.method));
  if (r.method == Method::kMirror) {
    const Eigen::Vector4d deg = r.geometry.mirror_angles / unit::kDeg;
    w.key("mirror_angles_deg")
        .begin_object()
        .field("alpha1", deg[0])
        .field("alpha2", deg[2])
        .field("theta1", deg[1])
        .field("theta2", deg[3])
        .end_object();
  }
  if (r.method == Method::kLevel) w.field("mirror_azimuth_deg", r.geometry.alpha_rad / unit::kDeg);
  if (r.combined) write_block(w, "noise", *r.noise);
  write_block(w, "one_sigma", r.one_sigma, &r.one_sigma_components, r.method);
  w.field("orientation", r.orientation.name);
  if (r.combined) {
    w.key("parts").begin_object();
    for (ErrorMeasure m : {ErrorMeasure::kAzimuth, ErrorMeasure::kEast, ErrorMeasure::kNorth, ErrorMeasure::kTotal, ErrorMeasure::kUp})
      w.key(measure_name(m))
          .begin_object()
          .field("calibration_rad", measure_value(r.one_sigma, m))
          .field("combined_arcsec", measure_value(*r.combined, m) / unit::kArcsec)
          .field("combined_rad", measure_value(*r.combined, m))
          .field("noise_rad", measure_value(*r.noise, m))
          .field("quantization_rad", measure_value(*r.quantization_one_sigma, m))
          .end_object();
    w.end_object();
  }
  if (r.quantization)
    write_block(w, "quantization", *r.quantization, &r.quantization_components, r.method,
                r.quantization_attainable ? &*r.quantization_attainable : nullptr, &r);
  if (r.combined) write_block(w, "quantization_one_sigma", *r.quantization_one_sigma);
  w.key("sensitivity").begin_object();
  w.key("dT");
  write_rows(w, r.sensitivity.J_dT_dx);
  w.key("dTTt");
  write_rows(w, r.sensitivity.J_dTTt_dx);
  if (r.method == Method::kLevel) {
    w.key("dTTt_dalpha");
    write_vec(w, r.sensitivity.J_dTTt_dalpha);
    w.key("dT_dalpha");
    write_vec(w, r.sensitivity.J_dT_dalpha);
  }
  w.key("inputs").begin_array();
  for (const auto& name : alignment_input_names(r.method)) w.string(name);
  w.end_array();
  w.end_object();
  write_block(w, "worst_case", r.worst_case, &r.worst_case_components, r.method);
  w.end_object();
}

}  // namespace

std::string budget_json_text(const BudgetRequest& req, const std::vector<BudgetResult>& results, const nlohmann::json& targets) {
  std::string text;
  text.reserve(8192 + 17000 * results.size());
  JsonWriter w(text);
  w.begin_object();
  w.key("inputs").tree(budget_inputs_to_json(req));
  w.field("isu_version", isu_version());
  w.key("results").begin_array();
  for (const auto& r : results) write_result(w, r);
  w.end_array();
  w.field("schema", "isu.budget/1");
  if (!targets.is_null()) w.key("targets").tree(targets);
  w.end_object();
  if (!w.first_non_finite().empty()) throw std::runtime_error("refusing to write a non-finite number at " + w.first_non_finite());
  return text;
}

nlohmann::json budget_to_json(const BudgetRequest& req, const std::vector<BudgetResult>& results) {
  return nlohmann::json::parse(budget_json_text(req, results));
}

nlohmann::json target_answers_to_json(const BudgetTarget& t, const std::vector<BudgetResult>& results,
                                      const std::vector<TargetAnswer>& answers) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < results.size() && i < answers.size(); ++i) {
    const auto& a = answers[i];
    nlohmann::json e = {{"orientation", results[i].orientation.name},
                        {"method", method_name(results[i].method)},
                        {"met", a.dt_s.has_value()},
                        {"calibration_rad", a.calibration_rad},
                        {"floor_rad", a.floor_rad}};
    // Level alignment's azimuth is the autocollimator's: no data time changes it.
    if (results[i].method == Method::kLevel && t.measure == ErrorMeasure::kAzimuth) e["given_by"] = "autocollimator";
    if (a.dt_s) {
      e["dt_s"] = *a.dt_s;
      e["dt_min"] = *a.dt_s / unit::kMinute;
    } else {
      e["reason"] = a.reason;
      if (a.floor_dt_s > 0.0) e["floor_dt_s"] = a.floor_dt_s;
    }
    out.push_back(e);
  }
  return {{"target", t.text},
          {"measure", measure_name(t.measure)},
          {"target_rad", t.target_rad},
          {"target_arcsec", t.target_rad / unit::kArcsec},
          {"basis", "the combined one-sigma (calibration, quantization, noise) at the data time"},
          {"results", out}};
}

void require_finite(const nlohmann::json& j, const std::string& path) {
  std::string where;
  if (find_non_finite(j, where)) {
    where.insert(0, path);
    throw std::runtime_error("refusing to write a non-finite number at " + (where.empty() ? "/" : where));
  }
}

}  // namespace isu
