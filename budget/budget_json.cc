#include "budget/budget_json.h"

#include <cmath>
#include <stdexcept>

#include "models/units.h"
#include "models/version.h"

namespace isu {
namespace {

nlohmann::json mat(const Mat3& m) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) j.push_back({m(i, 0), m(i, 1), m(i, 2)});
  return j;
}

nlohmann::json rows(const Jacobian9& J) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < J.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int k = 0; k < J.cols(); ++k) row.push_back(J(i, k));
    j.push_back(row);
  }
  return j;
}

nlohmann::json vec(const Eigen::VectorXd& v) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) j.push_back(v[i]);
  return j;
}

// The attainable worst case beside the bound it refines, and the readout errors' signs at the
// vertex of the largest total rotation.
nlohmann::json attainable_to_json(const AttainableWorstCase& w, const ErrorBlock& bound, const BudgetResult& r) {
  const double as = unit::kArcsec;
  nlohmann::json j;
  j["rule"] = "the largest value any set of readout errors within their bounds produces (every vertex of the box of errors); "
              "the block's cone angles and total rotation are upper bounds from per-element bounds";
  j["cone_angles_rad"] = {{"up", w.cone.up}, {"east", w.cone.east}, {"north", w.cone.north}};
  j["cone_angles_arcsec"] = {{"up", w.cone.up / as}, {"east", w.cone.east / as}, {"north", w.cone.north / as}};
  j["total_rotation_rad"] = w.total;
  j["total_rotation_arcsec"] = w.total / as;
  j["azimuth_rad"] = w.azimuth;
  j["azimuth_arcsec"] = w.azimuth / as;
  auto ratio = [](double a, double b) { return b > 0.0 ? a / b : 1.0; };
  j["bound_over_attainable"] = {{"up", ratio(bound.cone.up, w.cone.up)},
                                {"east", ratio(bound.cone.east, w.cone.east)},
                                {"north", ratio(bound.cone.north, w.cone.north)},
                                {"total", ratio(bound.total, w.total)}};
  nlohmann::json signs = nlohmann::json::object();
  std::size_t i = 0;
  for (int k = 0; k < 6; ++k) {
    if (r.method == Method::kLevel && k < 3) continue;
    if (i < w.total_signs.size())
      signs[std::string(k < 3 ? "gyro" : "accelerometer") + std::to_string(k % 3 + 1)] = w.total_signs[i++];
  }
  j["total_rotation_signs"] = signs;
  return j;
}

}  // namespace

nlohmann::json error_block_to_json(const ErrorBlock& b, const ComponentErrors& c, Method method) {
  nlohmann::json j = error_block_to_json(b);
  j["component_sigma"] = {{"g", vec(c.g)}, {"w", vec(c.w)}};
  if (method == Method::kMirror) j["component_sigma"]["mirror_rad"] = vec(c.mirror_rad);
  return j;
}

nlohmann::json error_block_to_json(const ErrorBlock& b) {
  nlohmann::json j;
  j["dT"] = mat(b.dT);
  j["dTTt"] = mat(b.dTTt);
  j["cone_angles_rad"] = {{"up", b.cone.up}, {"east", b.cone.east}, {"north", b.cone.north}};
  j["total_rotation_rad"] = b.total;
  const double as = unit::kArcsec;
  j["cone_angles_arcsec"] = {{"up", b.cone.up / as}, {"east", b.cone.east / as}, {"north", b.cone.north / as}};
  j["total_rotation_arcsec"] = b.total / as;
  const double azimuth = measure_value(b, ErrorMeasure::kAzimuth);
  j["azimuth_rad"] = azimuth;
  j["azimuth_arcsec"] = azimuth / as;
  nlohmann::json contributors = nlohmann::json::array();
  for (const auto& s : b.contributors) {
    contributors.push_back({{"name", std::string(s.name)},
                            {"size", s.display.text()},
                            {"share",
                             {{"dTTt_12", s.dTTt_12},
                              {"dTTt_13", s.dTTt_13},
                              {"dTTt_23", s.dTTt_23},
                              {"up", s.up},
                              {"east", s.east},
                              {"north", s.north},
                              {"total", s.total}}}});
  }
  j["contributors"] = contributors;
  if (b.correlation_share_total != 0.0) j["correlation_share_total"] = b.correlation_share_total;
  return j;
}

nlohmann::json budget_to_json(const BudgetRequest& req, const std::vector<BudgetResult>& results) {
  nlohmann::json j;
  j["schema"] = "isu.budget/1";
  j["isu_version"] = isu_version();
  nlohmann::json inputs;
  inputs["spec"] = spec_to_json(req.spec);
  inputs["latitude_deg"] = req.earth.latitude_rad / unit::kDeg;
  inputs["gravity_m_s2"] = req.earth.gravity_m_s2;
  inputs["earth_rate_deg_h"] = req.earth.earth_rate_rad_s / unit::kDegPerHour;
  inputs["aids"] = aids_to_string(req.aids);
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
  for (const auto& o : req.orientations) orientations.push_back({{"name", o.name}, {"T", mat(o.T_earth_from_body)}});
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
  j["inputs"] = inputs;

  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : results) {
    nlohmann::json e;
    e["orientation"] = r.orientation.name;
    e["method"] = method_name(r.method);
    e["latitude_deg"] = r.latitude_deg;
    e["T"] = mat(r.orientation.T_earth_from_body);
    nlohmann::json sens;
    sens["inputs"] = alignment_input_names(r.method);
    sens["dT"] = rows(r.sensitivity.J_dT_dx);
    sens["dTTt"] = rows(r.sensitivity.J_dTTt_dx);
    if (r.method == Method::kLevel) {
      sens["dT_dalpha"] = vec(r.sensitivity.J_dT_dalpha);
      sens["dTTt_dalpha"] = vec(r.sensitivity.J_dTTt_dalpha);
      e["mirror_azimuth_deg"] = r.geometry.alpha_rad / unit::kDeg;
    }
    if (r.method == Method::kMirror) {
      Eigen::Vector4d deg = r.geometry.mirror_angles / unit::kDeg;
      e["mirror_angles_deg"] = {{"alpha1", deg[0]}, {"theta1", deg[1]}, {"alpha2", deg[2]}, {"theta2", deg[3]}};
    }
    e["sensitivity"] = sens;
    e["one_sigma"] = error_block_to_json(r.one_sigma, r.one_sigma_components, r.method);
    e["worst_case"] = error_block_to_json(r.worst_case, r.worst_case_components, r.method);
    if (r.quantization) {
      e["quantization"] = error_block_to_json(*r.quantization, r.quantization_components, r.method);
      if (r.quantization_attainable) e["quantization"]["attainable"] = attainable_to_json(*r.quantization_attainable, *r.quantization, r);
    }
    if (r.combined) {
      e["quantization_one_sigma"] = error_block_to_json(*r.quantization_one_sigma);
      e["noise"] = error_block_to_json(*r.noise);
      e["combined"] = error_block_to_json(*r.combined);
      nlohmann::json parts;
      for (ErrorMeasure m : {ErrorMeasure::kUp, ErrorMeasure::kEast, ErrorMeasure::kNorth, ErrorMeasure::kAzimuth, ErrorMeasure::kTotal})
        parts[measure_name(m)] = {{"calibration_rad", measure_value(r.one_sigma, m)},
                                  {"quantization_rad", measure_value(*r.quantization_one_sigma, m)},
                                  {"noise_rad", measure_value(*r.noise, m)},
                                  {"combined_rad", measure_value(*r.combined, m)},
                                  {"combined_arcsec", measure_value(*r.combined, m) / unit::kArcsec}};
      e["parts"] = parts;
    }
    const double lin = r.check.linear_total_rotation_rad, exact = r.check.exact_total_rotation_rad;
    e["linearization_check"] = {{"x", vec(r.check.x)},
                                {"dalpha_rad", r.check.dalpha_rad},
                                {"linear_total_rotation_rad", lin},
                                {"exact_total_rotation_rad", exact},
                                {"relative_difference", std::max(lin, exact) > 0.0 ? std::abs(exact - lin) / std::max(lin, exact) : 0.0},
                                {"tolerance", kLinearizationTolerance},
                                {"breaks_down", r.linearization_breaks_down()},
                                {"one_sigma_beyond_first_order", r.beyond_first_order()},
                                {"first_order_limit_rad", kFirstOrderLimitRad}};
    out.push_back(e);
  }
  j["results"] = out;
  return j;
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

namespace {

// The first non-finite number's JSON pointer, or false; the path is built only for the one found
// (building it for every element took most of the check's time).
bool find_non_finite(const nlohmann::json& j, std::string& where) {
  if (j.is_number_float()) return !std::isfinite(j.get<double>());
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      if (find_non_finite(it.value(), where)) {
        where.insert(0, "/" + it.key());
        return true;
      }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      if (find_non_finite(j[i], where)) {
        where.insert(0, "/" + std::to_string(i));
        return true;
      }
  }
  return false;
}

}  // namespace

void require_finite(const nlohmann::json& j, const std::string& path) {
  std::string where;
  if (find_non_finite(j, where)) {
    where.insert(0, path);
    throw std::runtime_error("refusing to write a non-finite number at " + (where.empty() ? "/" : where));
  }
}

}  // namespace isu
