// The Python module `isu` (pybind11): the engine's budget, calibration time, calibration and
// simulation, called with keyword arguments and returning what the command line's JSON holds, as
// plain dicts and lists with NumPy arrays for numeric arrays (a budget's sensitivities are 9 x 6,
// a calibration's covariance 72 x 72). Bad input raises ValueError with isu's one-line message.
// docs/python.md says what each function takes and returns.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/eval.h>

#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "allocate/allocation.h"
#include "allocate/trade.h"
#include "budget/alignment_method.h"
#include "navigate/navigation.h"
#include "navigate/navigation_json.h"
#include "navigate/rest_error_model.h"
#include "budget/budget.h"
#include "budget/budget_json.h"
#include "calibration/calibration_simulation.h"
#include "calibration/calibration_solve.h"
#include "calibration/plan_design.h"
#include "calibration/plan_design_report.h"
#include "calibration/noise_option.h"
#include "calibration/tableless_calibration.h"
#include "calibration/tableless_json.h"
#include "calibration/tableless_spec.h"
#include "caltime/caltime.h"
#include "imu_log/calibrated_log.h"
#include "caltime/caltime_json.h"
#include "models/data_time.h"
#include "models/enum_names.h"
#include "models/input_error.h"
#include "models/input_file.h"
#include "models/json_fields.h"
#include "models/orientation.h"
#include "models/units.h"
#include "imu_log/allan_analysis.h"
#include "imu_log/allan_deviations.h"
#include "models/noise_import.h"
#include "models/cases_dir.h"
#include "verify/published.h"
#include "models/instrument_spec.h"
#include "models/version.h"
#include "reports/report_run.h"
#include "budget/target_answer_text.h"
#include "result_class_py.h"
#include "simulate/sim_config.h"
#include "simulate/simulate_json.h"
#include "simulate/simulation.h"

namespace py = pybind11;

namespace isu {
namespace {

// --- From Python values to the engine's. ---

// A JSON input given as a dict (or list) in Python.
nlohmann::json json_of(const py::handle& value) {
  // NumPy arrays (as isu's own results hold) as lists.
  const py::cpp_function as_list([](const py::object& o) -> py::object {
    if (py::hasattr(o, "tolist")) return o.attr("tolist")();
    throw py::type_error("not JSON serialisable");
  });
  // allow_nan=False: JSON has no NaN or infinity, and json.dumps would write them as bare words.
  std::string text;
  try {
    text = py::module_::import("json").attr("dumps")(value, py::arg("default") = as_list, py::arg("allow_nan") = false).cast<std::string>();
  } catch (const py::error_already_set& e) {
    if (!e.matches(PyExc_ValueError)) throw;
    throw InputError("the dict given", "holds a NaN or an infinity; allowed: finite numbers");
  }
  // The same limit as an input file (ISU_MAX_INPUT_MB, 64 MiB by default), checked before it is read.
  if (text.size() > max_input_bytes())
    throw InputError("the dict given", std::to_string(text.size() >> 20) + " MiB as JSON; allowed: at most " +
                                           std::to_string(max_input_bytes() >> 20) + " MiB (ISU_MAX_INPUT_MB raises it)");
  return parse_json_text(text, "");
}

// A list argument's length, checked before any of it is used: a list of a million entries would run
// for minutes. The limits are docs/hardening.md's.
constexpr std::size_t kMaxListEntries = 1000;    // set=, target=
constexpr std::size_t kMaxDataTimes = 10000;     // dt_min= of caltime
void check_list_length(const std::string& field, std::size_t n, std::size_t max) {
  if (n > max) throw InputError(field, std::to_string(n) + " entries; allowed: at most " + std::to_string(max));
}

std::vector<std::string> words(const py::handle& value, const std::string& field) {
  std::vector<std::string> out;
  if (py::isinstance<py::str>(value)) {
    std::stringstream in(value.cast<std::string>());  // "a,b" as the command line takes it
    for (std::string w; std::getline(in, w, ',');) out.push_back(w);
  } else if (py::isinstance<py::sequence>(value)) {
    for (const auto& item : value.cast<py::sequence>()) {
      if (!py::isinstance<py::str>(item)) throw InputError(field, "expected a string or a list of strings");
      out.push_back(item.cast<std::string>());
    }
  } else {
    throw InputError(field, "expected a string or a list of strings");
  }
  return out;
}

InstrumentSpec spec_of(const py::handle& spec, const std::vector<std::string>& set) {
  check_list_length("set", set.size(), kMaxListEntries);
  InstrumentSpec s;
  if (spec.is_none()) {
    s = default_instrument_spec();
  } else if (py::isinstance<py::str>(spec)) {
    const std::string name = spec.cast<std::string>();
    s = name == "chart6-10" || name == "default" ? default_instrument_spec() : load_instrument_spec(name);
  } else if (py::isinstance<py::dict>(spec)) {
    s = parse_instrument_spec(json_of(spec), "spec");
  } else {
    throw InputError("spec", "expected \"chart6-10\", a spec file's path or a dict (isu.instrument/1)");
  }
  apply_overrides(s, set);
  return s;
}

std::vector<Orientation> orientations_of(const py::handle& orientation, double latitude_rad) {
  std::vector<Orientation> out;
  if (py::isinstance<py::str>(orientation) ||
      (py::isinstance<py::list>(orientation) && py::len(orientation) > 0 && py::isinstance<py::str>(orientation.cast<py::list>()[0]))) {
    return parse_orientation_arguments(words(orientation, "orientation"), latitude_rad, "orientation");
  }
  // A matrix T (body to earth, rows U, E, N): anything NumPy reads as 3 x 3.
  py::array_t<double> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(orientation);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 3)
    throw InputError("orientation", "expected case1..case4, all, an orientation file, a list of them, or a 3 x 3 matrix T");
  Mat3 T;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) T(r, c) = a.at(r, c);
  out.push_back(orientation_from_matrix(T, "matrix", "orientation"));
  return out;
}

template <typename E>
std::vector<E> choices_of(const py::handle& value, const std::string& field, const std::vector<E>& all, const char* (*name)(E)) {
  return parse_enum_list(words(value, field), field, all, name);
}

// --- From the engine's JSON to Python. ---

// An array of numbers becomes a NumPy array (float64, or int64 when all are whole), an array of
// equal-length arrays of numbers a 2-D one; everything else plain Python.
py::object to_python(const nlohmann::json& j);

std::optional<py::object> numeric_array(const nlohmann::json& j) {
  if (j.empty()) return std::nullopt;
  bool integers = true;
  auto is_numbers = [&](const nlohmann::json& a) {
    for (const auto& v : a) {
      if (!v.is_number()) return false;
      integers = integers && v.is_number_integer();
    }
    return true;
  };
  if (is_numbers(j)) {
    if (integers) {
      py::array_t<long long> out(py::ssize_t(j.size()));
      for (std::size_t i = 0; i < j.size(); ++i) out.mutable_at(py::ssize_t(i)) = j[i].get<long long>();
      return out;
    }
    py::array_t<double> out(py::ssize_t(j.size()));
    for (std::size_t i = 0; i < j.size(); ++i) out.mutable_at(py::ssize_t(i)) = j[i].get<double>();
    return out;
  }
  const std::size_t cols = j[0].is_array() ? j[0].size() : 0;
  if (cols == 0) return std::nullopt;
  integers = false;  // a matrix is always float64
  for (const auto& row : j)
    if (!row.is_array() || row.size() != cols || !is_numbers(row)) return std::nullopt;
  py::array_t<double> out({py::ssize_t(j.size()), py::ssize_t(cols)});
  for (std::size_t r = 0; r < j.size(); ++r)
    for (std::size_t c = 0; c < cols; ++c) out.mutable_at(py::ssize_t(r), py::ssize_t(c)) = j[r][c].get<double>();
  return out;
}

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      if (auto a = numeric_array(j)) return *a;
      py::list out;
      for (const auto& v : j) out.append(to_python(v));
      return out;
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (const auto& [k, v] : j.items()) out[py::str(k)] = to_python(v);
      return out;
    }
    default: return py::none();
  }
}

// --- The results: isu.Result, a dict shown short (python/result_class.py). ---

py::object& result_class() {
  static py::object* cls = new py::object();  // never destroyed: it outlives the interpreter's teardown order
  return *cls;
}
py::object as_result(const py::object& d) { return result_class()(d); }

// --- The functions. ---

// A budget's request from the keywords budget and report share.
BudgetRequest budget_request_of(const py::object& spec, const py::object& orientation, double latitude, const py::object& method,
                                std::optional<double> dt_min, const std::vector<std::string>& set, std::optional<std::string> earth_rate,
                                std::optional<std::string> gravity, std::optional<std::string> aids, std::optional<std::string> spectra,
                                std::optional<std::string> bubble) {
  BudgetRequest req;
  req.spec = spec_of(spec, set);
  req.earth = earth_from_text(latitude, earth_rate, gravity);
  if (aids) req.aids = parse_aids(*aids, "aids");
  req.methods = parse_methods(words(method, "method"), "method");
  req.orientations = orientations_of(orientation, req.earth.latitude_rad);
  if (dt_min) req.dt_s = data_time_s_from_minutes(*dt_min, "dt_min", format_number(*dt_min));
  if (spectra) req.spectra = load_spectra(*spectra, "spectra");
  if (bubble) req.bubble = parse_bubble(*bubble, "bubble");
  return req;
}

py::object py_budget(const py::object& spec, const py::object& orientation, double latitude, const py::object& method,
                  std::optional<double> dt_min, const std::vector<std::string>& set, std::optional<std::string> earth_rate,
                  std::optional<std::string> gravity, std::optional<std::string> aids, std::optional<std::string> spectra,
                  std::optional<std::string> bubble, const std::vector<std::string>& target) {
  const BudgetRequest req = budget_request_of(spec, orientation, latitude, method, dt_min, set, earth_rate, gravity, aids, spectra, bubble);
  check_list_length("target", target.size(), kMaxListEntries);
  std::vector<BudgetTarget> targets;
  for (const auto& t : target) targets.push_back(parse_budget_target(t, "target"));
  const auto results = run_budget(req);
  nlohmann::json j = budget_to_json(req, results);
  for (const auto& a : answer_targets(req, results, targets)) j["targets"].push_back(target_answers_to_json(a.target, results, a.answers));
  require_finite(j);
  return as_result(to_python(j));
}

py::object py_navigate(const py::object& spec, const py::object& orientation, double latitude, const std::string& method,
                       std::optional<double> dt_min, const std::vector<std::string>& set, std::optional<std::string> earth_rate,
                       std::optional<std::string> gravity, std::optional<std::string> aids, std::optional<std::string> spectra,
                       const std::string& initial, const std::string& vertical, double vertical_time_constant_s, double duration_min,
                       double output_interval_s, double step_s, std::optional<std::string> trajectory) {
  NavigateOptions o;
  o.budget = budget_request_of(spec, orientation, latitude, py::str(method), dt_min, set, earth_rate, gravity, aids, spectra, std::nullopt);
  if (o.budget.orientations.size() != 1)
    throw InputError("orientation", std::to_string(o.budget.orientations.size()) + " orientations; allowed: one (navigation is at rest in one)");
  if (o.budget.methods.size() != 1)
    throw InputError("method", "\"" + excerpt(method) + "\" names " + std::to_string(o.budget.methods.size()) +
                                   " methods; allowed: one of level, gyrocompass, mirror");
  o.orientation = o.budget.orientations.front();
  o.method = o.budget.methods.front();
  o.initial = parse_initial_attitude(initial, "initial");
  o.vertical = parse_vertical_channel(vertical, "vertical");
  o.vertical_time_constant_s = vertical_time_constant_s;
  o.duration_s = duration_min * unit::kMinute;
  o.output_interval_s = output_interval_s;
  o.step_s = step_s;
  if (trajectory) {
    o.trajectory = load_trajectory(*trajectory, "trajectory", o.budget.earth.latitude_rad, ned_from_uen() * o.orientation.T_earth_from_body,
                                   std::min(o.step_s, o.output_interval_s));
  }
  std::string why;
  if (!o.IsValid(&why)) {
    for (const auto& [field, name] : std::vector<std::pair<std::string, std::string>>{{"NavigateOptions.duration_s", "duration_min"},
                                                                                       {"NavigateOptions.output_interval_s", "output_interval_s"},
                                                                                       {"NavigateOptions.step_s", "step_s"},
                                                                                       {"NavigateOptions.vertical_time_constant_s", "vertical_time_constant_s"}})
      if (why.rfind(field, 0) == 0) throw InputError(name, why.substr(field.size() + 2));
    throw InputError("", why);
  }
  nlohmann::json j = navigation_to_json(run_navigation(o));
  require_finite(j);
  return as_result(to_python(j));
}

// isu allocate's --target (one text or a list) as the allocation's targets; InputError naming "target".
std::vector<AllocationTarget> allocation_targets_of(const py::object& target, double latitude_rad) {
  const std::vector<std::string> texts = words(target, "target");
  if (texts.empty()) throw InputError("target", "missing; allowed: one or more CASE.METHOD.MEASURE=VALUE, e.g. all.gyrocompass.azimuth=1mrad");
  check_list_length("target", texts.size(), kMaxListEntries);
  std::vector<AllocationTarget> out;
  for (const auto& t : texts)
    for (auto& x : parse_allocation_targets(t, latitude_rad, "target")) out.push_back(std::move(x));
  return out;
}

// at_least={"gyro.bias": "0.001 deg/h"} as SI least one-sigmas; InputError naming "at_least".
std::map<std::string, double> at_least_of(const std::map<std::string, std::string>& at_least) {
  std::map<std::string, double> out;
  for (const auto& [name, value] : at_least) out[name] = parse_at_least(name + "=" + value, "at_least").second;
  return out;
}

py::object py_allocate(const py::object& target, const py::object& spec, double latitude, std::optional<double> dt_min,
                       const std::vector<std::string>& set, std::optional<std::string> earth_rate, std::optional<std::string> gravity,
                       std::optional<std::string> aids, std::optional<std::string> spectra, const std::map<std::string, double>& weight,
                       bool at_most_baseline, const std::map<std::string, std::string>& at_least) {
  AllocateOptions o;
  o.budget = budget_request_of(spec, py::str("case1"), latitude, py::str("level"), dt_min, set, earth_rate, gravity, aids, spectra, std::nullopt);
  o.targets = allocation_targets_of(target, o.budget.earth.latitude_rad);
  o.weights = weight;
  o.at_most_baseline = at_most_baseline;
  o.at_least = at_least_of(at_least);
  std::string why;
  if (!o.IsValid(&why)) {
    if (why.rfind("AllocateOptions.weights.", 0) == 0) throw InputError("weight", why.substr(std::string("AllocateOptions.weights.").size()));
    throw InputError("", why);
  }
  const AllocationResult r = allocate(o);
  nlohmann::json j = allocation_to_json(o, r);
  j["spec"] = spec_to_json(r.spec);
  require_finite(j);
  return as_result(to_python(j));
}

py::object py_trade(const std::string& catalogue, const py::object& target, double latitude, std::optional<double> dt_min,
                    std::optional<std::string> earth_rate, std::optional<std::string> gravity, std::optional<std::string> aids,
                    const std::map<std::string, double>& weight, const std::map<std::string, std::string>& at_least, int threads) {
  TradeOptions o;
  o.budget = budget_request_of(py::none(), py::str("case1"), latitude, py::str("level"), dt_min, {}, earth_rate, gravity, aids, std::nullopt,
                               std::nullopt);
  o.targets = allocation_targets_of(target, o.budget.earth.latitude_rad);
  o.weights = weight;
  o.at_least = at_least_of(at_least);
  o.catalogue = load_catalogue(catalogue, "catalogue");
  if (o.budget.dt_s) o.catalogue.alignment_times_s = {*o.budget.dt_s};
  o.budget.dt_s.reset();
  o.threads = threads;
  std::string why;
  if (!o.IsValid(&why)) {
    if (why.rfind("TradeOptions.threads", 0) == 0) throw InputError("threads", why.substr(std::string("TradeOptions.threads: ").size()));
    if (why.find("AllocateOptions.weights.") != std::string::npos) throw InputError("weight", why);
    throw InputError("", why);
  }
  nlohmann::json j = trade_to_json(o, run_trade(o));
  require_finite(j);
  return as_result(to_python(j));
}

py::object py_caltime(const py::object& spec, std::optional<std::string> spectra, const py::object& sensor, const py::object& axis,
                   const py::object& bubble, const py::object& kernel, const std::vector<double>& dt_min, double latitude,
                   std::optional<std::string> target, const std::vector<std::string>& set) {
  CaltimeConditions c;
  c.spec = spec_of(spec, set);
  c.earth = earth_from_text(latitude, std::nullopt, std::nullopt);
  const CaltimeSpectra s = spectra ? load_spectra(*spectra) : source_spectra();
  const auto sensors = choices_of(sensor, "sensor", kAllSensors, sensor_name);
  const auto axes = choices_of(axis, "axis", kAllAxes, axis_name);
  const auto bubbles = choices_of(bubble, "bubble", kAllBubbles, bubble_name);
  const auto kernels = choices_of(kernel, "kernel", kAllKernels, kernel_name);
  if (dt_min.empty()) throw InputError("dt_min", "empty; allowed: data times from 0.001 to 1e6 minutes");
  check_list_length("dt_min", dt_min.size(), kMaxDataTimes);
  std::vector<double> dt_s;
  for (double m : dt_min) dt_s.push_back(data_time_s_from_minutes(m, "dt_min", format_number(m)));
  std::optional<std::pair<std::string, double>> goal;
  if (target) goal = parse_target(*target, "target");
  const std::vector<CaltimeRow> rows = caltime_rows(c, s, sensors, axes, bubbles, kernels, dt_s, goal);
  // The same document as isu caltime --out writes.
  nlohmann::json j = caltime_document(c, s, spectra.value_or("the source's Tables A-1, A-2, A-3"), rows, std::nullopt);
  require_finite(j);
  return as_result(to_python(j));
}

py::object py_calibrate(const py::object& readings, const py::object& plan, const py::object& truth, const py::object& noise_arg,
                     bool quantization, unsigned long long seed, const py::object& spec, bool hold_unobservable, bool robust) {
  if (readings.is_none() && plan.is_none()) throw InputError("readings", "missing; allowed: readings (a file or a dict) or a plan to simulate");
  if (!readings.is_none() && !plan.is_none()) throw InputError("readings", "given with a plan; allowed: readings or a plan to simulate, not both");
  CalibrationReadings r;
  if (!readings.is_none()) {
    r = py::isinstance<py::str>(readings) ? load_readings(readings.cast<std::string>()) : parse_readings(json_of(readings), "readings");
  } else {
    const CalibrationPlan parsed = py::isinstance<py::str>(plan) ? load_calibration_plan(plan.cast<std::string>(), "plan")
                                                                 : parse_calibration_plan(json_of(plan), "plan");
    SimulationOptions o;
    o.seed = seed;
    o.quantization = quantization;
    const InstrumentSpec inst = spec_of(spec, {});
    // As the command line: the spec's own noise terms (in the source's laboratory) when it has
    // them, else none, unless asked.
    const std::string noise = noise_arg.is_none() ? (inst.has_instrument_noise() ? "spec" : "none") : noise_arg.cast<std::string>();
    if (noise == "none") o.noise = NoiseModel::kNone;
    else if (noise == "source") o.noise = NoiseModel::kSource;
    else if (noise == "spec" && inst.has_instrument_noise()) o.noise = NoiseModel::kSpec;
    else throw InputError("noise", "\"" + excerpt(noise) + "\"; allowed: none, source, spec (a spec with noise terms)");
    const Eigen::VectorXd t = truth.is_none() ? example_truth() : parameters_from_json(json_of(truth), "truth");
    r = simulate_readings(parsed, inst, t, o);
  }
  SolveOptions so;
  so.hold_unobservable = hold_unobservable;
  so.robust = robust;
  so.quantization = r.quantized;
  const CalibrationResult res = calibrate(r, so);
  nlohmann::json j = calibration_to_json(r, res);
  require_finite(j);
  py::dict out = to_python(j).cast<py::dict>();
  // The flat parameter vectors, in the order of out["parameters"] (display units).
  out["estimate"] = py::array_t<double>(res.estimate.size(), res.estimate.data());
  out["one_sigma"] = py::array_t<double>(res.one_sigma.size(), res.one_sigma.data());
  if (r.truth) out["truth"] = py::array_t<double>(r.truth->size(), r.truth->data());  // simulated readings know it
  return as_result(out);
}

// A raw log from its file(s) and format, as the command line's --log/--log-gyro/--log-accel/--log-format.
ImuLog log_of(const std::optional<std::string>& log, const std::optional<std::string>& log_gyro, const std::optional<std::string>& log_accel,
              const std::optional<std::string>& log_format) {
  const LogFormat format = log_format ? parse_log_format(*log_format, "log_format") : LogFormat{};
  if (log && (log_gyro || log_accel)) throw InputError("log", "given with log_gyro/log_accel; allowed: one file (log) or two (log_gyro and log_accel)");
  if (log) return read_imu_log(*log, format);
  if (!log_gyro || !log_accel) throw InputError(log_gyro ? "log_accel" : "log_gyro", "missing; allowed: log_gyro with log_accel, or log");
  if (*log_gyro == *log_accel) throw InputError("log_accel", "\"" + excerpt(*log_accel) + "\" is the same file as log_gyro; allowed: two files");
  return read_imu_log_pair(*log_gyro, *log_accel, format);
}

double gravity_of(const py::handle& g) {
  if (g.is_none()) return 9.80665;
  if (py::isinstance<py::str>(g)) return parse_quantity(g.cast<std::string>(), dim::kAcceleration, "gravity", "9.81744 m/s^2, 1 g");
  return g.cast<double>();
}

// isu calibrate --log without a rate table: isu.calibration/1 as a dict, with "spec" (the calibrated
// isu.instrument/1, the unseen terms held at `spec`'s prior) and the triads' covariances as arrays.
py::object py_calibrate_log(std::optional<std::string> log, std::optional<std::string> log_gyro, std::optional<std::string> log_accel,
                            std::optional<std::string> log_format, const py::object& gravity, const std::string& sigma_from,
                            const py::object& spec) {
  const ImuLog l = log_of(log, log_gyro, log_accel, log_format);
  TablelessOptions o;
  o.gravity_m_s2 = gravity_of(gravity);
  if (sigma_from == "prior") o.sigma_from = SigmaFrom::kPrior;
  else if (sigma_from == "fit") o.sigma_from = SigmaFrom::kFit;
  else if (sigma_from == "larger") o.sigma_from = SigmaFrom::kLarger;
  else throw InputError("sigma_from", "\"" + excerpt(sigma_from) + "\"; allowed: prior, fit, larger");
  if (std::string why; !o.IsValid(&why)) throw InputError("", why);
  const InstrumentSpec prior = spec_of(spec, {});
  check_calibrated_frame_mounting(prior.mounting, "spec");
  if (!spec.is_none()) o.prior = tableless_prior(prior, "spec");
  TablelessResult r;
  {
    py::gil_scoped_release release;
    r = calibrate_without_table(l, o);
  }
  name_design_targets(r, prior.mounting, "spec");
  nlohmann::json j = tableless_to_json(l, o, r);
  j["spec"] = spec_to_json(tableless_calibrated_spec(r, prior, l.source, !spec.is_none(), "spec"));
  require_finite(j);
  py::dict out = to_python(j).cast<py::dict>();
  out["accelerometer_covariance"] = py::cast(r.accel.covariance);
  out["gyro_covariance"] = py::cast(r.gyro.covariance);
  return as_result(out);
}

// A table-less calibration (a file of isu calibrate --log, or the dict isu.calibrate_log returned) as
// the triads that turn a log's counts into units.
RawToPhysical raw_to_physical_of(const py::object& calibration) {
  if (py::isinstance<py::str>(calibration)) return raw_to_physical_from_calibration(calibration.cast<std::string>(), "calibration");
  // A dict of isu.calibrate_log holds NumPy arrays besides its JSON: only the triads and the log's units matter.
  if (!py::isinstance<py::dict>(calibration)) throw InputError("calibration", "expected a file's path or a dict (isu.calibrate_log)");
  const py::dict d = calibration.cast<py::dict>();
  py::dict part;
  for (const char* key : {"triads", "log"})
    if (d.contains(key)) part[key] = d[key];
  return raw_to_physical_from_json(json_of(part), "calibration");
}

// isu apply-calibration: the log in physical units, {"t": (n,), "gyro": (n, 3) rad/s, "accelerometer": (n, 3) m/s^2}.
py::object py_apply_calibration(std::optional<std::string> log, std::optional<std::string> log_gyro, std::optional<std::string> log_accel,
                                std::optional<std::string> log_format, const py::object& calibration) {
  if (calibration.is_none()) throw InputError("calibration", "missing; allowed: an isu.calibration/1 file or dict (isu.calibrate_log)");
  const RawToPhysical cal = raw_to_physical_of(calibration);
  const ImuLog out = apply_calibration(log_of(log, log_gyro, log_accel, log_format), cal, "calibration");
  py::dict d;
  d["t"] = py::array_t<double>(py::ssize_t(out.size()), out.t_s.data());
  d["gyro"] = py::cast(Eigen::MatrixXd(out.gyro));
  d["accelerometer"] = py::cast(Eigen::MatrixXd(out.accel));
  d["frame"] = cal.frame;
  return d;
}

// isu allan: the Allan analysis of a still log (isu.allan/1), with the noise spec it gives under
// "spec" when the log is in units (or a calibration turns its counts into units).
py::object py_allan(std::optional<std::string> log, std::optional<std::string> log_gyro, std::optional<std::string> log_accel,
                    std::optional<std::string> log_format, const py::object& calibration, std::optional<double> start_s,
                    std::optional<double> end_s, const py::object& channels, const py::object& deviation, std::optional<std::string> taus,
                    double confidence, bool allow_motion) {
  const ImuLog l = log_of(log, log_gyro, log_accel, log_format);
  std::optional<RawToPhysical> cal;
  if (!calibration.is_none()) cal = raw_to_physical_of(calibration);
  const std::vector<std::string> names = channels.is_none() ? std::vector<std::string>{} : words(channels, "channels");
  AllanOptions o;
  o.refuse_motion = !allow_motion;
  if (!deviation.is_none()) {
    std::string text;
    for (const auto& w : words(deviation, "deviation")) text += (text.empty() ? "" : ",") + w;
    o.deviations = parse_deviations(text, "deviation");
  }
  if (taus) o.taus = parse_tau_set(*taus, "taus");
  o.confidence = confidence;
  if (std::string why; !o.IsValid(&why)) throw InputError("confidence", format_number(confidence) + "; allowed: a probability above 0 and below 1, e.g. 0.683 or 0.95");
  AllanAnalysis a;
  {
    py::gil_scoped_release release;
    a = analyse_allan(l, names, cal, start_s, end_s, o);
  }
  nlohmann::json j = allan_to_json(a);
  if (a.physical) j["spec"] = spec_to_json(allan_noise_spec(a));
  require_finite(j);
  return as_result(to_python(j));
}

// isu report: the report folder (index.html, budget.json, the charts, report.pdf with pdf=True), as
// the command line writes it; returns where it went.
py::object py_report(const std::string& dir, const py::object& spec, const py::object& orientation, double latitude,
                     const py::object& method, std::optional<double> dt_min, const std::vector<std::string>& set,
                     std::optional<std::string> spectra, int trials, const std::string& gnuplot, bool pdf, const std::string& chromium,
                     std::optional<std::string> log, std::optional<std::string> log_gyro, std::optional<std::string> log_accel,
                     std::optional<std::string> log_format, const py::object& calibration, std::optional<double> start_s,
                     std::optional<double> end_s, std::optional<std::string> appendix, const std::string& paper,
                     const std::vector<std::string>& target) {
  ReportOptions o;
  o.request = budget_request_of(spec, orientation, latitude, method, dt_min, set, std::nullopt, std::nullopt, std::nullopt, spectra,
                                std::nullopt);
  o.dir = dir;
  if (trials < 0 || trials > 100000)
    throw InputError("trials", std::to_string(trials) + " is not allowed; allowed: a whole number from 0 (no simulation) to 100000");
  o.trials = trials;
  if (appendix) o.appendix = parse_report_appendix(*appendix, "appendix");  // None: by the inputs
  o.paper = parse_report_paper(paper, "paper");
  check_list_length("target", target.size(), kMaxListEntries);
  for (const auto& t : target) o.targets.push_back(parse_budget_target(t, "target"));
  o.gnuplot = gnuplot;
  o.pdf = pdf;
  o.chromium = chromium;
  o.inputs.spec_file = py::isinstance<py::str>(spec) ? spec.cast<std::string>() : spec.is_none() ? "" : "a dict";
  o.inputs.spectra_file = spectra.value_or("");
  o.inputs.sets = set;
  o.inputs.command_line = "isu.report(dir=" + py::repr(py::str(dir)).cast<std::string>() + ", ...) from Python";
  if (log || log_gyro || log_accel) {
    o.log = log_of(log, log_gyro, log_accel, log_format);
    o.inputs.log_file = log ? *log : log_gyro.value_or("") + ", " + log_accel.value_or("");
    if (!calibration.is_none()) {
      o.calibration = raw_to_physical_of(calibration);
      o.inputs.calibration_file = py::isinstance<py::str>(calibration) ? calibration.cast<std::string>() : "a dict";
    }
    o.log_start_s = start_s;
    o.log_end_s = end_s;
  } else if (!calibration.is_none() || start_s || end_s) {
    throw InputError(!calibration.is_none() ? "calibration" : start_s ? "start_s" : "end_s",
                     "given without a log; allowed: with log= (or log_gyro= and log_accel=), for the Allan charts");
  }
  ReportOutcome r;
  {
    py::gil_scoped_release release;
    r = write_report(o);
  }
  nlohmann::json j = {{"schema", "isu.report/1"}, {"dir", r.dir}, {"index_html", r.index_html}, {"charts", r.charts},
                      {"charts_rendered", r.charts_rendered}, {"verified_records", r.verified_records},
                      {"appendix", report_appendix_name(r.appendix)}};
  if (!r.pdf.empty()) j["pdf"] = r.pdf;
  return as_result(to_python(j));
}

// isu import-noise: a Kalibr / allan_variance_ros imu.yaml as an instrument spec (isu.instrument/1),
// into `base` (a file or a dict; none: a spec with no calibration terms). Remarks are warnings.
py::object py_import_noise(const std::string& yaml, const py::object& base, std::optional<std::string> name) {
  std::optional<nlohmann::json> base_json;
  std::string label = yaml;
  if (py::isinstance<py::str>(base)) {
    label = base.cast<std::string>();
    base_json = read_json_file(label, "base");
  } else if (!base.is_none()) {
    label = "base";
    base_json = json_of(base);
  }
  const NoiseImport imported = import_noise(yaml, base_json ? &*base_json : nullptr, label, name);
  const py::object warn = py::module_::import("warnings").attr("warn");
  for (const auto& r : imported.remarks) warn("isu.import_noise: " + r, py::module_::import("builtins").attr("UserWarning"), 2);
  return as_result(to_python(nlohmann::json::parse(imported.document)));
}

// isu verify: every published record recomputed (isu.verify/1: the records as isu verify --json
// writes them, and their counts).
py::object py_verify(std::optional<std::string> published) {
  std::vector<VerifyOutcome> outcomes;
  {
    py::gil_scoped_release release;
    outcomes = verify_published(published.value_or(""), "published");
  }
  const VerifyCounts n = count_outcomes(outcomes);
  nlohmann::json j = {{"schema", "isu.verify/1"}, {"isu_version", isu_version()},
                      {"published", published.value_or(cases_dir("published"))},
                      {"counts", {{"records", outcomes.size()}, {"reproduce", n.reproduce}, {"readings", n.readings}, {"known_discrepancies", n.known}, {"failed", n.failed}}},
                      {"records", verify_outcomes_to_json(outcomes)}};
  return as_result(to_python(j));
}

// isu design-plan: the shortest calibration plan that meets target one-sigmas (isu.plan-design/1,
// the --report document, whose "plan" is the plan isu simulate-calibration and calibrate take).
py::object py_design_plan(const py::object& target, const py::object& budget_target, const py::object& spec,
                          const std::vector<std::string>& set, double latitude, std::optional<std::string> noise,
                          std::optional<std::string> laboratory, bool quantization, std::optional<int> max_positions,
                          std::optional<double> max_time_s, std::optional<double> total_time_s, double alignment_time_s,
                          const py::object& compare, std::optional<std::string> candidates, bool prior_targets,
                          const py::object& weak_from) {
  DesignOptions o;
  o.spec = spec_of(spec, set);
  o.earth = earth_from_text(latitude, std::nullopt, std::nullopt);
  const NoiseOption n = resolve_noise_option(noise, laboratory, o.spec, "noise", "laboratory");
  o.noise = noise_option_spectra(n);
  o.quantization = quantization;
  const auto targets = target.is_none() ? std::vector<std::string>{} : words(target, "target");
  const auto budget_targets = budget_target.is_none() ? std::vector<std::string>{} : words(budget_target, "budget_target");
  check_list_length("target", targets.size() + budget_targets.size(), kMaxListEntries);
  for (const auto& t : targets)
    for (auto& d : parse_coefficient_targets(t, "target")) o.targets.push_back(d);
  for (const auto& t : budget_targets) o.targets.push_back(parse_budget_design_target(t, o.spec, o.earth, "budget_target"));
  if (!weak_from.is_none())
    for (const auto& f : words(weak_from, "weak_from"))
      for (auto& d : weak_parameter_targets(f, "weak_from")) o.targets.push_back(d);
  o.prior_targets = prior_targets;
  if (candidates) set_candidate_kinds(*candidates, "candidates", o.candidates);
  // Checked here to name the keywords (DesignOptions::IsValid names its own fields).
  if (max_positions && (*max_positions < kMinDesignPositions || *max_positions > 100000))
    throw InputError("max_positions", std::to_string(*max_positions) + "; allowed: a whole number from " + std::to_string(kMinDesignPositions) +
                                          " (one reading of each gyro per position for its " + std::to_string(kGyroTermCount) + " terms) to 100000");
  if (max_time_s && !(*max_time_s > 0 && *max_time_s <= 365.0 * 86400))
    throw InputError("max_time_s", format_number(*max_time_s) + " s; allowed: above 0, up to a year (31536000 s)");
  if (total_time_s && !(*total_time_s > 0 && *total_time_s <= 365.0 * 86400))
    throw InputError("total_time_s", format_number(*total_time_s) + " s; allowed: above 0, up to a year (31536000 s)");
  if (max_positions) o.max_positions = *max_positions;
  if (max_time_s) o.max_total_time_s = *max_time_s;
  if (total_time_s) o.total_time_s = *total_time_s;
  if (o.targets.empty() && !o.total_time_s)
    throw InputError("target", "missing; allowed: target one-sigmas (target=\"gyro.bias=0.01deg/h\", budget_target="
                               "\"case2.gyrocompass.azimuth=20arcsec\") or a total time to spend best (total_time_s=14400)");
  if (!(alignment_time_s > 0 && alignment_time_s <= 1e8)) throw InputError("alignment_time_s", format_number(alignment_time_s) + "; allowed: above 0 s, up to 1e8 s");
  if (std::string why; !o.IsValid(&why)) throw InputError("", why);
  std::vector<std::string> files;
  if (compare.is_none() || (py::isinstance<py::str>(compare) && compare.cast<std::string>() == "plans")) files = plan_files(cases_dir("plans"));
  else if (!(py::isinstance<py::str>(compare) && compare.cast<std::string>() == "none")) files = words(compare, "compare");
  const std::vector<ComparedPlan> compared = load_compared_plans(files, "compare");  // read before the design, which takes the time
  DesignResult r;
  PlanDesignReportInputs in;
  {
    py::gil_scoped_release release;
    r = design_plan(o);
    in = plan_design_report_inputs(o, r, n, alignment_time_s, compared);
  }
  nlohmann::json j = plan_design_report_json(o, r, in);
  require_finite(j);
  return as_result(to_python(j));
}

py::object py_simulate(std::optional<std::string> preset, const py::object& config, std::optional<int> trials,
                    std::optional<unsigned long long> seed, std::optional<int> threads) {
  if (preset && !config.is_none()) throw InputError("config", "give a preset or a config, not both");
  std::string name = preset.value_or(config.is_none() ? "table5-1" : "");
  const nlohmann::json config_as_read = !config.is_none() ? (py::isinstance<py::str>(config) ? read_json_file(config.cast<std::string>(), "config")
                                                                                             : json_of(config))
                                                         : read_json_file(preset_path(name), "preset");
  const std::string label = !config.is_none() && py::isinstance<py::str>(config) ? config.cast<std::string>()
                            : config.is_none()                                   ? preset_path(name)
                                                                                 : std::string("config");
  SimConfig c = parse_sim_config(config_as_read, label);
  if (trials) {
    if (*trials < 1 || *trials > 100000000) throw InputError("trials", std::to_string(*trials) + "; allowed: a whole number from 1 to 100000000");
    c.trials = *trials;
  }
  if (seed) c.seed = *seed;
  if (threads && (*threads < 1 || *threads > 1024)) throw InputError("threads", std::to_string(*threads) + "; allowed: 1 to 1024");
  SimOutput output;
  {
    py::gil_scoped_release release;  // the trials run on the engine's threads
    output = run_simulation(c, 0, c.trials, threads.value_or(0));
  }
  nlohmann::json j = simulation_to_json(c, name, output, "", true, config_as_read);
  require_finite(j);
  return as_result(to_python(j));
}

}  // namespace
}  // namespace isu

PYBIND11_MODULE(_isu, m) {
  m.doc() = "isu: error budgets for the laboratory calibration and alignment of strapdown inertial sensing units (docs/python.md)";
  m.attr("__version__") = isu::isu_version();
  // Bad input and singular geometry are the caller's to fix: isu.InputError and isu.GeometryError,
  // both ValueErrors (so that `except ValueError` keeps working), with isu's one-line message; a
  // file that does not exist is FileNotFoundError, an output that cannot be written OSError.
  static py::exception<isu::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<isu::GeometryError> geometry_error(m, "GeometryError", PyExc_ValueError);
  input_error.doc() = "Bad input: the message names the argument or field, the value and what is allowed.";
  geometry_error.doc() = "A geometry the data cannot resolve (a singular orientation, an unobservable plan, a solve that did not converge).";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const isu::MissingFileError& e) {
      PyErr_SetString(PyExc_FileNotFoundError, e.what());
    } catch (const isu::InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const isu::GeometryError& e) {
      PyErr_SetString(geometry_error.ptr(), e.what());
    } catch (const isu::OutputError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });
  {
    py::dict scope;
    scope["__builtins__"] = py::module_::import("builtins");
    scope["__name__"] = "isu";  // so that the class reads isu.Result
    py::exec(kResultClassPy, scope);
    isu::result_class() = scope["Result"];
    m.attr("Result") = scope["Result"];
  }
  using namespace pybind11::literals;
  m.def("budget", &isu::py_budget,
        "The alignment error budget (isu.budget/1 as a dict): one result per orientation and method.",
        "spec"_a = py::none(), "orientation"_a = "all", "latitude"_a = 45.0, "method"_a = "level,gyrocompass",
        "dt_min"_a = py::none(), "set"_a = std::vector<std::string>{}, "earth_rate"_a = py::none(), "gravity"_a = py::none(),
        "aids"_a = py::none(), "spectra"_a = py::none(), "bubble"_a = py::none(), "target"_a = std::vector<std::string>{});
  m.def("navigate", &isu::py_navigate,
        "What the calibration costs in navigation (isu.navigate/1 as a dict, the one-sigmas over time as arrays), as isu navigate: "
        "the free-inertial error of the aligned system at rest.",
        "spec"_a = py::none(), "orientation"_a = "case1", "latitude"_a = 45.0, "method"_a = "gyrocompass", "dt_min"_a = py::none(),
        "set"_a = std::vector<std::string>{}, "earth_rate"_a = py::none(), "gravity"_a = py::none(), "aids"_a = py::none(),
        "spectra"_a = py::none(), "initial"_a = "aligned", "vertical"_a = "none", "vertical_time_constant_s"_a = 100.0,
        "duration_min"_a = 60.0, "output_interval_s"_a = 60.0, "step_s"_a = 1.0, "trajectory"_a = py::none());
  m.def("allocate", &isu::py_allocate,
        "The allocation (isu.allocation/1 as a dict, the allowable spec under \"spec\"), as isu allocate: the largest allowable "
        "one-sigmas that meet every requirement.",
        "target"_a = py::none(), "spec"_a = py::none(), "latitude"_a = 45.0, "dt_min"_a = py::none(), "set"_a = std::vector<std::string>{},
        "earth_rate"_a = py::none(), "gravity"_a = py::none(), "aids"_a = py::none(), "spectra"_a = py::none(),
        "weight"_a = std::map<std::string, double>{}, "at_most_baseline"_a = false, "at_least"_a = std::map<std::string, std::string>{});
  m.def("trade", &isu::py_trade,
        "The trade (isu.trade/1 as a dict), as isu allocate --catalogue: every combination of a catalogue's gyros, accelerometers and "
        "laboratories judged by the allocation, a designed plan, the time to target and the costs; the cheapest under \"best\".",
        "catalogue"_a, "target"_a = py::none(), "latitude"_a = 45.0, "dt_min"_a = py::none(), "earth_rate"_a = py::none(),
        "gravity"_a = py::none(), "aids"_a = py::none(), "weight"_a = std::map<std::string, double>{},
        "at_least"_a = std::map<std::string, std::string>{}, "threads"_a = 0);
  m.def("caltime", &isu::py_caltime, "Calibration-coefficient errors against data time (isu.caltime/1 as a dict).",
        "spec"_a = py::none(), "spectra"_a = py::none(), "sensor"_a = "both", "axis"_a = "both", "bubble"_a = "none",
        "kernel"_a = "exact", "dt_min"_a = std::vector<double>{2, 5, 10, 15, 20, 30, 40, 50}, "latitude"_a = 45.0,
        "target"_a = py::none(), "set"_a = std::vector<std::string>{});
  m.def("calibrate", &isu::py_calibrate,
        "The Ceres calibration solve (isu.calibration/1 as a dict, with estimate, one_sigma and covariance arrays), from "
        "readings or from a plan whose readings are simulated.",
        "readings"_a = py::none(), "plan"_a = py::none(), "truth"_a = py::none(), "noise"_a = py::none(), "quantization"_a = true,
        "seed"_a = 1ull, "spec"_a = py::none(), "hold_unobservable"_a = false, "robust"_a = false);
  m.def("calibrate_log", &isu::py_calibrate_log,
        "The calibration of a raw IMU log without a rate table (isu.calibration/1 as a dict, with the calibrated instrument spec "
        "under \"spec\" and the triads' covariances as arrays), as isu calibrate --log.",
        "log"_a = py::none(), "log_gyro"_a = py::none(), "log_accel"_a = py::none(), "log_format"_a = py::none(), "gravity"_a = py::none(),
        "sigma_from"_a = "larger", "spec"_a = py::none());
  m.def("apply_calibration", &isu::py_apply_calibration,
        "A raw IMU log in physical units through a table-less calibration's triads (t, gyro in rad/s, accelerometer in m/s^2), "
        "as isu apply-calibration.",
        "log"_a = py::none(), "log_gyro"_a = py::none(), "log_accel"_a = py::none(), "log_format"_a = py::none(), "calibration"_a = py::none());
  m.def("allan", &isu::py_allan,
        "The Allan analysis of a still raw log (isu.allan/1 as a dict, with the noise spec under \"spec\" when in units), as isu allan.",
        "log"_a = py::none(), "log_gyro"_a = py::none(), "log_accel"_a = py::none(), "log_format"_a = py::none(),
        "calibration"_a = py::none(), "start_s"_a = py::none(), "end_s"_a = py::none(), "channels"_a = py::none(),
        "deviation"_a = py::none(), "taus"_a = py::none(), "confidence"_a = 0.683, "allow_motion"_a = false);
  m.def("report", &isu::py_report,
        "The report folder (index.html, budget.json, charts, and report.pdf with pdf=True) as isu report writes it; returns "
        "where it went (isu.report/1 as a dict).",
        "dir"_a = "report", "spec"_a = py::none(), "orientation"_a = "all", "latitude"_a = 45.0, "method"_a = "level,gyrocompass",
        "dt_min"_a = py::none(), "set"_a = std::vector<std::string>{}, "spectra"_a = py::none(), "trials"_a = 100,
        "gnuplot"_a = "gnuplot", "pdf"_a = false, "chromium"_a = "chromium", "log"_a = py::none(), "log_gyro"_a = py::none(),
        "log_accel"_a = py::none(), "log_format"_a = py::none(), "calibration"_a = py::none(), "start_s"_a = py::none(),
        "end_s"_a = py::none(), "appendix"_a = py::none(), "paper"_a = "a4", "target"_a = std::vector<std::string>{});
  m.def("import_noise", &isu::py_import_noise,
        "A Kalibr / allan_variance_ros imu.yaml as an instrument spec (isu.instrument/1 as a dict), into base; as isu import-noise.",
        "yaml"_a, "base"_a = py::none(), "name"_a = py::none());
  m.def("design_plan", &isu::py_design_plan,
        "The shortest calibration plan that meets target one-sigmas (isu.plan-design/1 as a dict, the plan under \"plan\"), as isu design-plan.",
        "target"_a = py::none(), "budget_target"_a = py::none(), "spec"_a = py::none(), "set"_a = std::vector<std::string>{},
        "latitude"_a = 45.0, "noise"_a = py::none(), "laboratory"_a = py::none(), "quantization"_a = true,
        "max_positions"_a = py::none(), "max_time_s"_a = py::none(), "total_time_s"_a = py::none(), "alignment_time_s"_a = 600.0,
        "compare"_a = "plans", "candidates"_a = py::none(), "prior_targets"_a = false, "weak_from"_a = py::none());
  m.def("verify", &isu::py_verify, "Every published number of the source recomputed (isu.verify/1 as a dict), as isu verify --json.",
        "published"_a = py::none());
  m.def("simulate", &isu::py_simulate, "The Monte Carlo alignment simulation of Section 5 (isu.simulate/1 as a dict).",
        "preset"_a = py::none(), "config"_a = py::none(), "trials"_a = py::none(), "seed"_a = py::none(), "threads"_a = py::none());
}
