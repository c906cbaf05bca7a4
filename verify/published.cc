#include "verify/published.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "budget/budget.h"
#include "caltime/caltime.h"
#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/mounting.h"
#include "models/units.h"
#include "verify/published_spectra.h"

namespace isu {
namespace {

struct CaseKey {
  std::string orientation;
  Method method;
  bool operator<(const CaseKey& o) const {
    return orientation != o.orientation ? orientation < o.orientation : int(method) < int(o.method);
  }
};

// The source's conditions, computed once per orientation and method.
const BudgetResult& source_case(const std::string& orientation, Method method, const std::string& where) {
  static std::map<CaseKey, BudgetResult> cache;
  const CaseKey key{orientation, method};
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  BudgetRequest req;
  req.spec = default_instrument_spec();
  req.earth = Earth::source_default();
  req.dt_s = unit::kMinute;  // quantization for a data time of one minute
  int number = 0;
  for (int c = 1; c <= 4; ++c)
    if (orientation == "case" + std::to_string(c)) number = c;
  if (number == 0) throw InputError(where + ".orientation", "unknown \"" + excerpt(orientation) + "\"; allowed: case1..case4");
  const Orientation o = nominal_case(number, req.earth.latitude_rad);
  return cache.emplace(key, run_budget_case(req, o, method)).first->second;
}

// The normalised unit in which the source states each coefficient error (Chart 6-7):
// E1 = dR/W = dB g/W = dC g^2/W, E2 = d(1/dtheta)/(1/dtheta) = d(G.B) = dQ W,
// E3 = dD1/D1 = d(A.B) = dD2 g = dD3 g^2, E4 = dD0/g. Returns the group and the SI
// size of one unit of it for the coefficient.
std::pair<std::string, double> source_unit(int flat) {
  const Earth e = Earth::source_default();
  const double W = e.earth_rate_rad_s, g = e.gravity_m_s2;
  const TermInfo& info = coefficient_info(flat);
  const std::string group = info.group, name = info.name;
  if (flat < kInstrumentsPerKind * kGyroTermCount) {
    if (group == "bias") return {"E1", W};
    if (group == "unbalance") return {"E1", W / g};
    if (group == "compliance") return {"E1", W / (g * g)};
    if (group == "scale_factor" || group == "misalignment") return {"E2", 1.0};
    return {"E2", 1.0 / W};  // dynamic
  }
  if (group == "bias") return {"E4", g};
  if (group == "second_order") return {"E3", 1.0 / g};
  if (group == "third_order") return {"E3", 1.0 / (g * g)};
  return {"E3", 1.0};
}

// Which coefficients the source's worst-case sums include: it leaves out C_IO and Q_IS.
bool in_source_worst_case(int flat) {
  const std::string name = coefficient_info(flat).name;
  return !(flat < kInstrumentsPerKind * kGyroTermCount && (name == "compliance_IO" || name == "dynamic_IS"));
}

int component_index(const std::string& c, const std::string& where) {
  static const std::vector<std::string> names = {"g1", "g2", "g3", "w1", "w2", "w3"};
  const auto it = std::find(names.begin(), names.end(), c);
  if (it == names.end()) throw InputError(where, "unknown component \"" + excerpt(c) + "\"; allowed: g1, g2, g3, w1, w2, w3");
  return int(it - names.begin());
}

int element_row(const JsonObject& q, const std::string& matrix) {
  const int row = int(q.get_number("row")), col = int(q.get_number("col"));
  if (row < 1 || row > 3 || col < 1 || col > 3) throw InputError(q.path("row"), "row and col are 1-based, 1..3");
  return (matrix == "dTTt" ? 9 : 0) + 3 * (row - 1) + (col - 1);
}

std::string matrix_of(const JsonObject& q) {
  const std::string m = q.get_string("matrix");
  if (m != "dT" && m != "dTTt") throw InputError(q.path("matrix"), "unknown matrix \"" + excerpt(m) + "\"; allowed: dT, dTTt");
  return m;
}

// {"g": [3], "w": [3]} (either may be absent: zeros) as the 6 components.
Eigen::VectorXd component_values(const JsonObject& o) {
  o.allow_only({"g", "w"});
  Eigen::VectorXd v = Eigen::VectorXd::Zero(6);
  if (o.has("g")) v.head<3>() = o.get_vector3("g");
  if (o.has("w")) v.tail<3>() = o.get_vector3("w");
  return v;
}

Eigen::Matrix<double, 18, Eigen::Dynamic> stacked_alignment(const BudgetResult& r) {
  Eigen::Matrix<double, 18, Eigen::Dynamic> J(18, r.sensitivity.J_dT_dx.cols());
  J.topRows<9>() = r.sensitivity.J_dT_dx;
  J.bottomRows<9>() = r.sensitivity.J_dTTt_dx;
  return J;
}

}  // namespace

std::vector<PublishedRecord> load_published(const std::string& dir, const std::string& field) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir))
    throw InputError(field, "\"" + excerpt(dir) + "\" is not a directory; allowed: a folder of published records (cases/published)");
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  std::vector<PublishedRecord> out;
  std::map<std::string, std::string> first_place;  // record id -> where it was first given
  for (const auto& f : files) {
    const nlohmann::json j = read_json_file(f.string(), field);
    const JsonObject root(j, f.string());
    root.allow_only({"comment", "source", "records"});
    const auto& recs = root.raw("records");
    if (!recs.is_array()) throw InputError(root.path("records"), "expected an array of records");
    for (std::size_t i = 0; i < recs.size(); ++i) {
      const JsonObject r(recs[i], f.string() + ": records[" + std::to_string(i) + "]");
      r.allow_only({"id", "chart", "quantity", "printed", "printed_text", "tolerance", "status", "reason", "note", "ours",
                    "ours_tolerance", "reading"});
      PublishedRecord rec;
      rec.file = f.filename().string();
      rec.id = r.get_string("id");
      if (const auto seen = first_place.find(rec.id); seen != first_place.end())
        throw InputError(r.path("id"), "\"" + excerpt(rec.id) + "\" is also the id of " + seen->second +
                                           "; allowed: every record id once");
      first_place[rec.id] = f.filename().string() + ": records[" + std::to_string(i) + "]";
      rec.chart = r.get_string("chart");
      rec.quantity = parse_published_quantity(r.raw("quantity"), f.string() + ": " + rec.id);
      rec.printed = r.get_number("printed");
      rec.printed_text = r.has("printed_text") ? r.get_string("printed_text") : "";
      if (r.has("tolerance") && r.raw("tolerance").is_string()) {
        rec.tolerance_rule = r.get_string("tolerance");
        if (rec.tolerance_rule != "ten_trial_rms_99")
          throw InputError(r.path("tolerance"), "\"" + excerpt(rec.tolerance_rule) + "\"; allowed: a number (absolute) or \"ten_trial_rms_99\"");
      } else {
        rec.tolerance = r.get_number("tolerance");
        if (rec.tolerance < 0) throw InputError(r.path("tolerance"), format_number(rec.tolerance) + " is negative; allowed: zero or more");
      }
      if (rec.quantity.simulation.has_value() != !rec.tolerance_rule.empty())
        throw InputError(r.path("tolerance"), rec.quantity.simulation ? "a number on a simulation_rms record; allowed: \"ten_trial_rms_99\""
                                                                      : "\"ten_trial_rms_99\" on a " + rec.quantity.kind +
                                                                            " record; allowed: a number (absolute)");
      rec.status = r.get_string("status");
      if (rec.status != "reproduces" && rec.status != "known-discrepancy")
        throw InputError(r.path("status"), "\"" + excerpt(rec.status) + "\"; allowed: reproduces, known-discrepancy");
      if (r.has("reading")) {
        rec.reading = r.get_string("reading");
        if (rec.status != "reproduces" || rec.reading.empty())
          throw InputError(r.path("reading"), "on a " + rec.status + " record" + std::string(rec.reading.empty() ? " (empty)" : "") +
                                                  "; allowed: on a reproduces record, saying how the printed value was read");
      }
      if (rec.status == "known-discrepancy") rec.reason = r.get_string("reason");
      else if (r.has("reason")) rec.reason = r.get_string("reason");
      if (rec.status == "known-discrepancy" || r.has("ours") || r.has("ours_tolerance")) {
        // A known discrepancy must pin isu's own value: without it a regression of any size passes.
        rec.ours = r.get_number("ours");
        rec.ours_tolerance = r.get_number("ours_tolerance");
        if (!(rec.ours_tolerance >= 0))
          throw InputError(r.path("ours_tolerance"), format_number(rec.ours_tolerance) + " is negative; allowed: zero or more");
      }
      out.push_back(rec);
    }
  }
  if (out.empty())
    throw InputError(field, "\"" + excerpt(dir) + "\" holds no published records (" + std::to_string(files.size()) +
                                " .json files); allowed: a folder of record files such as cases/published");
  return out;
}

namespace {

// Each kind's parser reads and checks its fields once, when the records are loaded, and gives the
// computation with the values bound: a malformed record is refused before anything is computed.
using Evaluation = std::function<double()>;

// "case1".."case4", checked.
std::string orientation_of(const JsonObject& q) {
  const std::string o = q.get_string("orientation");
  for (int c = 1; c <= 4; ++c)
    if (o == "case" + std::to_string(c)) return o;
  throw InputError(q.path("orientation"), "unknown \"" + excerpt(o) + "\"; allowed: case1..case4");
}

Evaluation parse_t(const JsonObject& q) {
  q.allow_only({"kind", "orientation", "row", "col"});
  const std::string o = orientation_of(q);
  const int e = element_row(q, "dT");
  return [o, e] { return source_case(o, Method::kLevel, o).orientation.T_earth_from_body(e / 3, e % 3); };
}

// g.B_k / g and w.B_k / W of the nominal orientation
Evaluation parse_nominal_component(const JsonObject& q) {
  q.allow_only({"kind", "orientation", "component"});
  const std::string o = orientation_of(q);
  const int c = component_index(q.get_string("component"), q.path("component"));
  return [o, c] {
    const auto& r = source_case(o, Method::kGyrocompass, o);
    return c < 3 ? r.geometry.g_body[c] / r.geometry.earth.gravity_m_s2 : r.geometry.w_body[c - 3] / r.geometry.earth.earth_rate_rad_s;
  };
}

Evaluation parse_sensitivity(const JsonObject& q) {
  q.allow_only({"kind", "orientation", "method", "matrix", "row", "col", "input"});
  const Method m = parse_method(q.get_string("method"), q.path("method"));
  const std::string o = orientation_of(q);
  const int e = element_row(q, matrix_of(q));
  const int input = component_index(q.get_string("input"), q.path("input"));
  return [o, m, e, input] { return stacked_alignment(source_case(o, m, o))(e, input); };
}

Evaluation parse_component_sigma(const JsonObject& q) {
  q.allow_only({"kind", "orientation", "component"});
  const std::string o = orientation_of(q);
  const int c = component_index(q.get_string("component"), q.path("component"));
  return [o, c] {
    const auto& r = source_case(o, Method::kGyrocompass, o);
    return c < 3 ? r.one_sigma_components.g[c] : r.one_sigma_components.w[c - 3];
  };
}

Evaluation parse_one_sigma(const JsonObject& q) {
  q.allow_only({"kind", "orientation", "method", "matrix", "row", "col", "component_sigma"});
  const Method m = parse_method(q.get_string("method"), q.path("method"));
  const std::string o = orientation_of(q);
  const std::string matrix = matrix_of(q);
  const int e = element_row(q, matrix);
  if (q.has("component_sigma")) {
    // Section 4.3 with given (e.g. the source's printed) component one-sigmas.
    const Eigen::VectorXd sigma = component_values(q.child("component_sigma"));
    return [o, m, e, sigma] {
      const Eigen::VectorXd row = stacked_alignment(source_case(o, m, o)).row(e).transpose();
      return std::sqrt(row.cwiseProduct(sigma).squaredNorm());
    };
  }
  return [o, m, e, matrix] {
    const auto& r = source_case(o, m, o);
    return (matrix == "dT" ? r.one_sigma.dT : r.one_sigma.dTTt)((e % 9) / 3, e % 3);
  };
}

// The source states a gyro misalignment as G_k.B_j, B_j the body axis along which isu's spin or output
// axis lies; isu's angle tilts the input axis toward that axis itself (docs/mounting.md), so where the
// mounting points it along -B_j the source's coefficient is minus isu's (gyro 3's output axis, -B1).
double source_sign(int flat) {
  if (flat >= kInstrumentsPerKind * kGyroTermCount) return 1.0;
  const std::string name = coefficient_info(flat).name;
  const GyroAxes axes = source_mounting().gyro[std::size_t(flat / kGyroTermCount)];  // a copy: the mounting is a temporary
  if (name == "misalignment_O") return axes.output.sum();
  if (name == "misalignment_S") return axes.spin.sum();
  return 1.0;
}

Evaluation parse_error_coefficient(const JsonObject& q) {
  q.allow_only({"kind", "orientation", "component", "coefficient"});
  const std::string o = orientation_of(q);
  const int c = component_index(q.get_string("component"), q.path("component"));
  const int flat = coefficient_index(q.get_string("coefficient"));
  if (flat < 0) throw InputError(q.path("coefficient"), "unknown coefficient \"" + excerpt(q.get_string("coefficient")) + "\"");
  return [o, c, flat] { return source_sign(flat) * source_case(o, Method::kGyrocompass, o).components.J_x_dcoef(c, flat) * source_unit(flat).second; };
}

Evaluation parse_worst_coefficient(const JsonObject& q) {
  q.allow_only({"kind", "orientation", "group", "component", "method", "matrix", "row", "col", "component_bounds"});
  const std::string group = q.get_string("group");
  if (group != "E1" && group != "E2" && group != "E3" && group != "E4")
    throw InputError(q.path("group"), "\"" + excerpt(group) + "\"; allowed: E1, E2, E3, E4");
  const bool component = q.has("component");
  const Method m = component ? Method::kGyrocompass : parse_method(q.get_string("method"), q.path("method"));
  const std::string o = orientation_of(q);
  if (q.has("component_bounds")) {
    // Charts 6-8, 6-9 the source's way: sum_k |c_k| x (the Chart 6-7 bound of component k).
    if (component) throw InputError(q.path("component_bounds"), "applies to a matrix element, not a component");
    const Eigen::VectorXd b = component_values(q.child("component_bounds"));
    const int e = element_row(q, matrix_of(q));
    return [o, m, e, b] { return Eigen::VectorXd(stacked_alignment(source_case(o, m, o)).row(e).transpose()).cwiseAbs().dot(b); };
  }
  // The row of J_out_coef (or of J_x_coef for a component) that the record asks for.
  const int c = component ? component_index(q.get_string("component"), q.path("component")) : -1;
  const int e = component ? -1 : element_row(q, matrix_of(q));
  return [o, m, c, e, group] {
    const auto& r = source_case(o, m, o);
    const Eigen::VectorXd row = c >= 0 ? Eigen::VectorXd(r.components.J_x_dcoef.row(c).transpose())
                                       : Eigen::VectorXd((stacked_alignment(r).row(e) * r.components.J_x_dcoef).transpose());
    double sum = 0.0;
    for (int i = 0; i < kCoefficientCount; ++i) {
      const auto [g, size] = source_unit(i);
      if (g == group && in_source_worst_case(i)) sum += std::abs(row[i]) * size;
    }
    return sum;
  };
}

Evaluation parse_quantization_component(const JsonObject& q) {
  q.allow_only({"kind", "component"});
  const std::string c = q.get_string("component");
  if (c != "w" && c != "g") throw InputError(q.path("component"), "\"" + excerpt(c) + "\"; allowed: g, w");
  return [c] {
    const auto& r = source_case("case1", Method::kGyrocompass, "case1");
    return c == "w" ? r.quantization_components.w.maxCoeff() : r.quantization_components.g.maxCoeff();
  };
}

Evaluation parse_quantization_alignment(const JsonObject& q) {
  q.allow_only({"kind", "orientation", "method", "measure", "instrument", "worst"});
  const Method m = parse_method(q.get_string("method"), q.path("method"));
  const std::string o = orientation_of(q);
  int instrument = -1;  // one instrument's readout alone, e.g. the east gyro; -1: all of them
  std::string name;
  if (q.has("instrument")) {
    static const std::vector<std::string> names = {"gyro1", "gyro2", "gyro3", "accelerometer1", "accelerometer2", "accelerometer3"};
    name = q.get_string("instrument");
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw InputError(q.path("instrument"), "\"" + excerpt(name) + "\"; allowed: gyro1..3, accelerometer1..3");
    instrument = int(it - names.begin());
  }
  // "bound" (the default): the measure of the per-element bounds, as the source computes it
  // (Section 3.3: the elements' worst cases into the Chart 4-3 measures); "attainable": the
  // largest any set of readout errors within their bounds produces.
  const std::string worst = q.has("worst") ? q.get_string("worst") : "bound";
  if (worst != "bound" && worst != "attainable") throw InputError(q.path("worst"), "\"" + excerpt(worst) + "\"; allowed: bound, attainable");
  const std::string measure = q.get_string("measure");
  if (measure != "azimuth" && measure != "up_cone" && measure != "total")
    throw InputError(q.path("measure"), "\"" + excerpt(measure) + "\"; allowed: azimuth, up_cone, total");
  return [o, m, instrument, name, worst, measure] {
    const double as = unit::kArcsec;
    const auto& r = source_case(o, m, o);
    // Data time one minute: the value is (error x dt) in arcsec min.
    std::vector<PropagationInput> inputs;
    if (instrument >= 0) {
      const InstrumentSpec spec = default_instrument_spec();
      PropagationInput in;
      in.name = name;
      in.size = (instrument < 3 ? spec.gyro_quantization_pulses : spec.accel_quantization_pulses) / unit::kMinute;
      in.J = stacked_alignment(r) * r.components.J_x_dpulse_rate.col(instrument);
      inputs.push_back(in);
    }
    if (worst == "attainable") {
      const AttainableWorstCase w = inputs.empty() ? *r.quantization_attainable : attainable_worst_case(inputs);
      return (measure == "azimuth" ? w.azimuth : measure == "up_cone" ? w.cone.up : w.total) / as;
    }
    const ErrorBlock b = inputs.empty() ? *r.quantization : propagate_worst_case(inputs);
    return (measure == "azimuth" ? b.dTTt(1, 2) : measure == "up_cone" ? b.cone.up : b.total) / as;
  };
}

// Charts 2-1, 2-2: beta x dt, in deg, s, s, g s
Evaluation parse_caltime_quantization(const JsonObject& q) {
  q.allow_only({"kind", "term"});
  const std::string t = q.get_string("term");
  if (t != "beta1") term_value(CoefficientErrors(), t);  // an unknown term is refused here, naming the allowed ones
  return [t] {
    const CoefficientErrors e = quantization_errors(CaltimeConditions(), 1.0);
    return t == "beta1" ? e.beta1_deg_h / 3600.0 : term_value(e, t);
  };
}

// Appendix A.4: a + b/dt + c/dt^2 + d dt
Evaluation parse_caltime_contribution(const JsonObject& q) {
  q.allow_only({"kind", "sensor", "axis", "bubble", "kernel", "source", "coefficient", "report_level", "dt_range_s",
                "environment_acceleration_g2_per_hz"});
  CaltimeConditions c;
  if (q.has("report_level")) c.report_level = q.get_number("report_level");
  const Sensor sensor = parse_sensor(q.get_string("sensor"), q.path("sensor"));
  const SensorAxis axis = parse_axis(q.get_string("axis"), q.path("axis"));
  const BubbleModel bubble = q.has("bubble") ? parse_bubble(q.get_string("bubble"), q.path("bubble")) : BubbleModel::kNone;
  const KernelChoice kernel = q.has("kernel") ? parse_kernel(q.get_string("kernel"), q.path("kernel")) : KernelChoice::kReport;
  const auto range = q.get_number_array("dt_range_s", 2);
  CaltimeSpectra spectra = source_spectra();
  // Another reading of Table A-3 (docs/caltime.md): what it would give.
  if (q.has("environment_acceleration_g2_per_hz"))
    spectra.environment_acceleration =
        spectrum_from_flat_pieces(q, "environment_acceleration_g2_per_hz", unit::kStandardGravity * unit::kStandardGravity);
  const std::string source = q.get_string("source");
  const std::string which = q.get_string("coefficient");
  if (which != "constant" && which != "per_dt" && which != "per_dt2" && which != "dt")
    throw InputError(q.path("coefficient"), "\"" + excerpt(which) + "\"; allowed: constant, per_dt, per_dt2, dt");
  return [=] {
    const auto k = contribution_coefficients(c, spectra, sensor, axis, bubble, kernel, source, range[0], range[1]);
    return which == "constant" ? k.constant : which == "per_dt" ? k.per_dt : which == "per_dt2" ? k.per_dt2 : k.dt;
  };
}

// simulation_rms: the selection among a preset's results; the simulation verifier ranges it.
SimulationSelection parse_simulation_selection(const JsonObject& q) {
  q.allow_only({"kind", "preset", "select"});
  SimulationSelection s;
  s.preset = q.get_string("preset");
  const JsonObject sel = q.child("select");
  sel.allow_only({"estimator", "orientation", "K", "dt_s", "accelerometer_ft_s", "gyro_rad", "word_bits", "noise", "step"});
  for (const auto& [key, field] : {std::pair<const char*, std::optional<std::string> SimulationSelection::*>{"estimator", &SimulationSelection::estimator},
                                   {"orientation", &SimulationSelection::orientation},
                                   {"noise", &SimulationSelection::noise}})
    if (sel.has(key)) s.*field = sel.get_string(key);
  for (const auto& [key, field] : {std::pair<const char*, std::optional<double> SimulationSelection::*>{"K", &SimulationSelection::K},
                                   {"dt_s", &SimulationSelection::dt_s},
                                   {"accelerometer_ft_s", &SimulationSelection::accelerometer_ft_s},
                                   {"gyro_rad", &SimulationSelection::gyro_rad},
                                   {"word_bits", &SimulationSelection::word_bits},
                                   {"step", &SimulationSelection::step}})
    if (sel.has(key)) s.*field = sel.get_number(key);
  return s;
}

// Every record kind and its parser: the one table (docs/published-numbers.md lists the kinds).
const std::vector<std::pair<std::string, Evaluation (*)(const JsonObject&)>>& record_kinds() {
  static const std::vector<std::pair<std::string, Evaluation (*)(const JsonObject&)>> kinds = {
      {"T", parse_t},
      {"nominal_component", parse_nominal_component},
      {"sensitivity", parse_sensitivity},
      {"component_sigma", parse_component_sigma},
      {"one_sigma", parse_one_sigma},
      {"error_coefficient", parse_error_coefficient},
      {"worst_coefficient", parse_worst_coefficient},
      {"quantization_component", parse_quantization_component},
      {"quantization_alignment", parse_quantization_alignment},
      {"caltime_quantization", parse_caltime_quantization},
      {"caltime_contribution", parse_caltime_contribution},
      {"spectrum_piece", parse_spectrum_piece},
      {"spectrum_rms", parse_spectrum_rms},
  };
  return kinds;
}

}  // namespace

PublishedQuantity parse_published_quantity(const nlohmann::json& quantity, const std::string& where) {
  const JsonObject q(quantity, where + ": quantity");
  PublishedQuantity out;
  out.kind = q.get_string("kind");
  // What the report's charts pick records by.
  for (const auto& [key, field] : {std::pair<const char*, std::string PublishedQuantity::*>{"orientation", &PublishedQuantity::orientation},
                                   {"method", &PublishedQuantity::method},
                                   {"measure", &PublishedQuantity::measure}})
    if (q.has(key) && q.raw(key).is_string()) out.*field = q.get_string(key);
  if (out.kind == "simulation_rms") {
    out.simulation = parse_simulation_selection(q);
    return out;
  }
  std::string allowed = "simulation_rms";
  for (const auto& [name, parse] : record_kinds()) {
    if (name == out.kind) {
      out.evaluate = parse(q);
      return out;
    }
    allowed += ", " + name;
  }
  throw InputError(q.path("kind"), "unknown kind \"" + excerpt(out.kind) + "\"; allowed: " + allowed);
}

std::vector<VerifyOutcome> verify_records(const std::vector<PublishedRecord>& records, const ExtraEvaluator& extra) {
  std::vector<VerifyOutcome> out;
  for (const auto& rec : records) {
    VerifyOutcome o;
    o.record = rec;
    const std::optional<RangeEvaluation> ranged = extra ? extra(rec) : std::nullopt;
    if (ranged) {
      o.ours = ranged->ours;
      o.ranged = true;
      o.low = ranged->low;
      o.high = ranged->high;
      o.difference = o.ours - rec.printed;
      o.within = rec.printed >= o.low && rec.printed <= o.high;
      o.ours_moved = rec.ours && !(std::abs(o.ours - *rec.ours) <= rec.ours_tolerance);
      o.ok = (rec.status == "reproduces") == o.within && !o.ours_moved;
      out.push_back(o);
      continue;
    }
    if (!rec.tolerance_rule.empty() || !rec.quantity.evaluate)
      throw InputError(rec.file + ": " + rec.id + ": tolerance", "\"" + excerpt(rec.tolerance_rule) + "\" and a " + rec.quantity.kind +
                                                                   " quantity: a ranged record (kind simulation_rms) needs the simulation verifier");
    o.ours = rec.quantity.evaluate();
    o.difference = o.ours - rec.printed;
    o.within = std::abs(o.difference) <= rec.tolerance;
    o.ours_moved = rec.ours && !(std::abs(o.ours - *rec.ours) <= rec.ours_tolerance);
    o.ok = (rec.status == "reproduces") == o.within && !o.ours_moved;
    out.push_back(o);
  }
  return out;
}

}  // namespace isu
