// The Python module `isu` (pybind11): the engine's budget, calibration time, calibration and
// simulation, called with keyword arguments and returning what the command line's JSON holds, as
// plain dicts and lists with NumPy arrays for numeric arrays (a budget's sensitivities are 9 x 6,
// a calibration's covariance 72 x 72). Bad input raises ValueError with isu's one-line message.
// docs/python.md says what each function takes and returns.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "budget/alignment_method.h"
#include "budget/budget.h"
#include "budget/budget_json.h"
#include "calibration/calibration_simulation.h"
#include "calibration/calibration_solve.h"
#include "caltime/caltime.h"
#include "caltime/caltime_json.h"
#include "models/data_time.h"
#include "models/enum_names.h"
#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/orientation.h"
#include "models/units.h"
#include "models/version.h"
#include "simulate/sim_config.h"
#include "simulate/simulate_json.h"
#include "simulate/simulation.h"

namespace py = pybind11;

namespace isu {
namespace {

// --- From Python values to the engine's. ---

// A JSON input given as a dict (or list) in Python.
nlohmann::json json_of(const py::handle& value) {
  const std::string text = py::module_::import("json").attr("dumps")(value).cast<std::string>();
  return parse_json_text(text, "");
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
  for (const auto& assignment : set) apply_override(s, assignment);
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

// --- The functions. ---

py::object py_budget(const py::object& spec, const py::object& orientation, double latitude, const py::object& method,
                  std::optional<double> dt_min, const std::vector<std::string>& set, std::optional<std::string> earth_rate,
                  std::optional<std::string> gravity, std::optional<std::string> aids, std::optional<std::string> spectra,
                  std::optional<std::string> bubble, const std::vector<std::string>& target) {
  BudgetRequest req;
  req.spec = spec_of(spec, set);
  req.earth = earth_from_text(latitude, earth_rate, gravity);
  if (aids) req.aids = parse_aids(*aids, "aids");
  req.methods = parse_methods(words(method, "method"), "method");
  req.orientations = orientations_of(orientation, req.earth.latitude_rad);
  if (dt_min) req.dt_s = data_time_s_from_minutes(*dt_min, "dt_min", format_number(*dt_min));
  if (spectra) req.spectra = load_spectra(*spectra, "spectra");
  if (bubble) req.bubble = parse_bubble(*bubble, "bubble");
  std::vector<BudgetTarget> targets;
  for (const auto& t : target) targets.push_back(parse_budget_target(t, "target"));
  const auto results = run_budget(req);
  nlohmann::json j = budget_to_json(req, results);
  NoiseVarianceCache cache(req);
  for (const auto& t : targets) j["targets"].push_back(target_answers_to_json(t, results, time_to_target(req, results, t, cache)));
  require_finite(j);
  return to_python(j);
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
  std::vector<double> dt_s;
  for (double m : dt_min) dt_s.push_back(data_time_s_from_minutes(m, "dt_min", format_number(m)));
  std::optional<std::pair<std::string, double>> goal;
  if (target) goal = parse_target(*target, "target");
  nlohmann::json curves = nlohmann::json::array();
  for (Sensor se : sensors)
    for (SensorAxis a : axes)
      for (BubbleModel b : bubbles) {
        const std::vector<double> allan = allan_deviation_curve(c, s, se, a, b, dt_s);
        for (KernelChoice k : kernels) {
          std::optional<TargetResult> t;
          if (goal) t = shortest_dt(c, s, se, a, b, k, goal->first, goal->second);
          curves.push_back(caltime_curve_to_json(caltime_curve(c, s, se, a, b, k, dt_s), allan, t));
        }
      }
  nlohmann::json j = {{"schema", "isu.caltime/1"}, {"isu_version", isu_version()}, {"curves", curves}};
  require_finite(j);
  return to_python(j);
}

py::object py_calibrate(const py::object& readings, const py::object& plan, const py::object& truth, const std::string& noise,
                     bool quantization, unsigned long long seed, const py::object& spec, bool hold_unobservable, bool robust) {
  if (readings.is_none() == plan.is_none()) throw InputError("readings", "give readings (a file or a dict) or a plan to simulate, not both or neither");
  CalibrationReadings r;
  if (!readings.is_none()) {
    r = py::isinstance<py::str>(readings) ? load_readings(readings.cast<std::string>()) : parse_readings(json_of(readings), "readings");
  } else {
    const nlohmann::json plan_json = py::isinstance<py::str>(plan) ? read_json_file(plan.cast<std::string>(), "plan") : json_of(plan);
    const std::string label = py::isinstance<py::str>(plan) ? plan.cast<std::string>() : "plan";
    SimulationOptions o;
    o.seed = seed;
    o.quantization = quantization;
    if (noise == "none") o.noise = NoiseModel::kNone;
    else if (noise == "source") o.noise = NoiseModel::kSource;
    else throw InputError("noise", "\"" + excerpt(noise) + "\"; allowed: none, source");
    const Eigen::VectorXd t = truth.is_none() ? example_truth() : parameters_from_json(json_of(truth), "truth");
    r = simulate_readings(plan_json, label, spec_of(spec, {}), t, o);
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
  return out;
}

py::object py_simulate(std::optional<std::string> preset, const py::object& config, std::optional<int> trials,
                    std::optional<unsigned long long> seed, std::optional<int> threads) {
  if (preset && !config.is_none()) throw InputError("config", "give a preset or a config, not both");
  std::string name = preset.value_or(config.is_none() ? "table5-1" : "");
  SimConfig c = !config.is_none() ? (py::isinstance<py::str>(config) ? load_sim_config(config.cast<std::string>())
                                                                      : parse_sim_config(json_of(config), "config"))
                                  : load_sim_config(preset_path(name));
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
  nlohmann::json j = simulation_to_json(c, name, output, "");
  require_finite(j);
  return to_python(j);
}

}  // namespace
}  // namespace isu

PYBIND11_MODULE(isu, m) {
  m.doc() = "isu: error budgets for the laboratory calibration and alignment of strapdown inertial sensing units (docs/python.md)";
  m.attr("__version__") = isu::isu_version();
  // Bad input and singular geometry are the caller's to fix: ValueError, with isu's message.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const isu::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const isu::GeometryError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  using namespace pybind11::literals;
  m.def("budget", &isu::py_budget,
        "The alignment error budget (isu.budget/1 as a dict): one result per orientation and method.",
        "spec"_a = py::none(), "orientation"_a = "all", "latitude"_a = 45.0, "method"_a = "level,gyrocompass",
        "dt_min"_a = py::none(), "set"_a = std::vector<std::string>{}, "earth_rate"_a = py::none(), "gravity"_a = py::none(),
        "aids"_a = py::none(), "spectra"_a = py::none(), "bubble"_a = py::none(), "target"_a = std::vector<std::string>{});
  m.def("caltime", &isu::py_caltime, "Calibration-coefficient errors against data time (isu.caltime/1 as a dict).",
        "spec"_a = py::none(), "spectra"_a = py::none(), "sensor"_a = "both", "axis"_a = "both", "bubble"_a = "none",
        "kernel"_a = "exact", "dt_min"_a = std::vector<double>{2, 5, 10, 15, 20, 30, 40, 50}, "latitude"_a = 45.0,
        "target"_a = py::none(), "set"_a = std::vector<std::string>{});
  m.def("calibrate", &isu::py_calibrate,
        "The Ceres calibration solve (isu.calibration/1 as a dict, with estimate, one_sigma and covariance arrays), from "
        "readings or from a plan whose readings are simulated.",
        "readings"_a = py::none(), "plan"_a = py::none(), "truth"_a = py::none(), "noise"_a = "none", "quantization"_a = true,
        "seed"_a = 1ull, "spec"_a = py::none(), "hold_unobservable"_a = false, "robust"_a = false);
  m.def("simulate", &isu::py_simulate, "The Monte Carlo alignment simulation of Section 5 (isu.simulate/1 as a dict).",
        "preset"_a = py::none(), "config"_a = py::none(), "trials"_a = py::none(), "seed"_a = py::none(), "threads"_a = py::none());
}
