#include "allocate/allocation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <nlopt.h>

#include <Eigen/QR>

#include "budget/error_measures.h"
#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/instrument_terms.h"
#include "models/instrument_spec.h"
#include "models/units.h"
#include "navigate/navigation.h"

namespace isu {
namespace {

// A navigation entry below this fraction of what its parts add up to is their cancellation's rounding.
constexpr double kCancelled = 1e-9;

// The square of a one-sigma measure made by one input of unit size: the measure of the block whose
// dT·Tᵀ elements are that input's column. Every measure is a root sum of element variances, so its
// square is the sum over inputs of these times each input's variance.
double measure_square_per_unit(const PropagationInput& in, ErrorMeasure m) {
  ErrorBlock b;
  for (int e = 0; e < 9; ++e) b.dTTt(e / 3, e % 3) = std::abs(in.J[9 + e]);
  b.cone = cone_angles(b.dTTt);
  b.total = total_rotation(b.dTTt);
  const double v = measure_value(b, m);
  return v * v;
}

// The dT·Tᵀ elements (row-major index) a measure is the root sum of squares of.
std::vector<int> measure_elements(ErrorMeasure m) {
  switch (m) {
    case ErrorMeasure::kAzimuth: return {5};
    case ErrorMeasure::kLevel:
    case ErrorMeasure::kUp: return {1, 2};
    case ErrorMeasure::kEast: return {3, 5};
    case ErrorMeasure::kNorth: return {6, 7};
    case ErrorMeasure::kTotal: return {1, 2, 5};
  }
  return {};
}

// A worst-case target: each of its elements' bound is fixed + sum_j C(e, j) sigma_j (the budget's
// worst-case sum with every bound three one-sigmas, as the allowable spec leaves them), and the
// measure is the root sum of squares of those bounds: convex in the one-sigmas.
struct WorstCase {
  Eigen::MatrixXd C;      // elements x terms: 3 |J_e,i|
  Eigen::VectorXd fixed;  // per element: the free terms' bounds
};

struct Problem {
  Eigen::MatrixXd a;        // targets x terms: each target's variance per unit variance of each term
  Eigen::VectorXd fixed;    // each target's variance from what is not allocated
  Eigen::VectorXd tau2;     // each target squared
  std::vector<int> vars;    // the terms the optimiser moves
  Eigen::VectorXd scale;    // per variable: v = scale * exp(y)
  Eigen::VectorXd weight;   // per variable
  std::vector<std::optional<WorstCase>> worst;  // per target: set for a worst-case target
  Eigen::VectorXd tau;      // each target
  int evaluations = 0;
};

double objective(unsigned n, const double* y, double* grad, void* data) {
  auto* p = static_cast<Problem*>(data);
  ++p->evaluations;
  double f = 0.0;
  for (unsigned i = 0; i < n; ++i) {
    f += 0.5 * p->weight[i] * y[i];
    if (grad) grad[i] = 0.5 * p->weight[i];
  }
  return f;
}

void constraints(unsigned m, double* c, unsigned n, const double* y, double* grad, void* data) {
  auto* p = static_cast<Problem*>(data);
  for (unsigned k = 0; k < m; ++k) {
    if (p->worst[k]) {
      const WorstCase& w = *p->worst[k];
      Eigen::VectorXd sigma(n);
      for (unsigned i = 0; i < n; ++i) sigma[i] = std::sqrt(p->scale[i] * std::exp(y[i]));
      Eigen::VectorXd B = w.fixed;
      for (unsigned i = 0; i < n; ++i) B += w.C.col(p->vars[i]) * sigma[i];
      const double value = B.norm();
      c[k] = value / p->tau[k] - 1.0;
      if (grad)
        for (unsigned i = 0; i < n; ++i)
          grad[k * n + i] = value > 0.0 ? B.dot(w.C.col(p->vars[i])) * 0.5 * sigma[i] / (value * p->tau[k]) : 0.0;
      continue;
    }
    double s = p->fixed[k];
    for (unsigned i = 0; i < n; ++i) {
      const double term = p->a(k, p->vars[i]) * p->scale[i] * std::exp(y[i]);
      s += term;
      if (grad) grad[k * n + i] = term / p->tau2[k];
    }
    c[k] = s / p->tau2[k] - 1.0;
  }
}

double weight_of(const std::map<std::string, double>& weights, const std::string& name, const std::string& group) {
  if (auto it = weights.find(name); it != weights.end()) return it->second;
  if (auto it = weights.find(group); it != weights.end()) return it->second;
  return 1.0;
}

}  // namespace

std::vector<AllocationTarget> parse_allocation_targets(const std::string& text, double latitude_rad, const std::string& field) {
  if (text.rfind("nav.", 0) == 0) {
    // nav[.CASE.METHOD].AXIS@TIME=LENGTH
    const auto at = text.find('@'), eq = text.find('=');
    if (at == std::string::npos || eq == std::string::npos || eq < at)
      throw InputError(field, "\"" + excerpt(text) + "\"; allowed: nav[.CASE.METHOD].AXIS@TIME=LENGTH, e.g. nav.horizontal@1h=1nmi");
    std::vector<std::string> parts;
    for (std::size_t b = 4, e; b <= at; b = e + 1) {
      e = std::min(text.find('.', b), at);
      parts.push_back(text.substr(b, e - b));
      if (e == at) break;
    }
    if (parts.size() != 1 && parts.size() != 3)
      throw InputError(field, "\"" + excerpt(text) + "\"; allowed: nav.AXIS@TIME=LENGTH or nav.CASE.METHOD.AXIS@TIME=LENGTH");
    const std::string axis = parts.back();
    const int axes = axis == "north" ? 1 : axis == "east" ? 2 : axis == "horizontal" ? 3 : 0;
    if (!axes) throw InputError(field, "\"" + excerpt(axis) + "\" in \"" + excerpt(text) + "\"; allowed: horizontal, north, east");
    const double time = parse_quantity(text.substr(at + 1, eq - at - 1), dim::kTime, field, "1h, 30min, 3600s");
    if (!(time >= 1.0 && time <= 30.0 * 86400.0))
      throw InputError(field, "\"" + excerpt(text.substr(at + 1, eq - at - 1)) + "\"; allowed: 1 s to 30 days");
    const double length = parse_quantity(text.substr(eq + 1), dim::kLength, field, "1nmi, 500m, 2km");
    if (!(length > 0.0)) throw InputError(field, "\"" + excerpt(text.substr(eq + 1)) + "\"; allowed: a length above 0");
    std::vector<AllocationTarget> out;
    const std::vector<Orientation> cases =
        parts.size() == 3 ? parse_orientation_arguments({parts[0]}, latitude_rad, field) : std::vector<Orientation>{nominal_case(1, latitude_rad)};
    const std::vector<Method> methods = parts.size() == 3 ? parse_methods({parts[1]}, field) : std::vector<Method>{Method::kGyrocompass};
    for (const Orientation& o : cases)
      for (Method m : methods) {
        AllocationTarget t{text, o, m, ErrorMeasure::kTotal, length};
        t.navigation = true;
        t.navigation_time_s = time;
        t.navigation_axes = axes;
        out.push_back(t);
      }
    return out;
  }
  const auto dot1 = text.find('.'), dot2 = dot1 == std::string::npos ? dot1 : text.find('.', dot1 + 1);
  if (dot2 == std::string::npos)
    throw InputError(field, "\"" + excerpt(text) + "\"; allowed: CASE.METHOD.MEASURE=VALUE, e.g. case1.gyrocompass.azimuth=1mrad or "
                                                   "all.level.up=5arcsec");
  const std::string which = text.substr(0, dot1), method = text.substr(dot1 + 1, dot2 - dot1 - 1);
  // MEASURE.worst: the worst case (every bound three one-sigmas) rather than the one-sigma.
  std::string rest = text.substr(dot2 + 1);
  const auto worst_at = rest.find(".worst=");
  const bool worst = worst_at != std::string::npos;
  if (worst) rest.erase(worst_at, std::string(".worst").size());
  const BudgetTarget t = parse_budget_target(rest, field);
  std::vector<AllocationTarget> out;
  for (const Orientation& o : parse_orientation_arguments({which}, latitude_rad, field))
    for (Method m : parse_methods({method}, field)) {
      AllocationTarget x{text, o, m, t.measure, t.target_rad};
      x.worst_case = worst;
      out.push_back(x);
    }
  return out;
}

std::vector<std::string> allocation_term_names() {
  std::vector<std::string> names;
  auto add = [&](const std::string& n) {
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  };
  for (int i = 0; i < kCoefficientCount; ++i) {
    add(std::string(i < kInstrumentsPerKind * kGyroTermCount ? "gyro." : "accelerometer.") + coefficient_info(i).group);
    add(coefficient_name(i));
  }
  for (const char* n : {"autocollimator", "autocollimator.azimuth", "autocollimator.zenith", "quantization", "gyro.quantization",
                        "accelerometer.quantization", "noise", "gyro.noise", "accelerometer.noise", "laboratory", "laboratory.tilt",
                        "laboratory.vibration"})
    add(n);
  return names;
}

std::pair<std::string, double> parse_at_least(const std::string& text, const std::string& field) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(field, "\"" + excerpt(text) + "\"; allowed: TERM=VALUE with its unit, e.g. gyro.bias=0.001deg/h or autocollimator=0.2arcsec");
  const std::string key = text.substr(0, eq);
  std::optional<Dimension> d;
  if (key == "autocollimator" || key == "autocollimator.azimuth" || key == "autocollimator.zenith") d = dim::kAngle;
  for (int i = 0; i < kCoefficientCount && !d; ++i) {
    const std::string group = std::string(i < kInstrumentsPerKind * kGyroTermCount ? "gyro." : "accelerometer.") + coefficient_info(i).group;
    if (coefficient_name(i) == key || group == key) d = coefficient_info(i).dimension;
  }
  if (!d)
    throw InputError(field, "\"" + excerpt(key) + "\"; allowed: a coefficient group (gyro.bias, accelerometer.misalignment, ...), a term "
                            "(gyro2.bias) or autocollimator");
  const double v = parse_quantity(text.substr(eq + 1), *d, field, "0.001deg/h, 5ug, 0.2arcsec");
  if (!(v >= 0.0)) throw InputError(field, "\"" + excerpt(text.substr(eq + 1)) + "\"; allowed: 0 or more");
  return {key, v};
}

bool AllocateOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& f, const std::string& what) {
    if (why) *why = "AllocateOptions." + f + ": " + what;
    return false;
  };
  std::string inner;
  if (!budget.IsValid(&inner)) return fail("budget", inner);
  if (targets.empty()) return fail("targets", "none; allowed: one or more requirements (CASE.METHOD.MEASURE=VALUE)");
  if (targets.size() > 1000) return fail("targets", std::to_string(targets.size()) + "; allowed: up to 1000");
  for (std::size_t k = 0; k < targets.size(); ++k)
    if (!(std::isfinite(targets[k].target_rad) && targets[k].target_rad > 0.0))
      return fail("targets[" + std::to_string(k) + "].target_rad", format_number(targets[k].target_rad) + "; allowed: above 0");
  const std::vector<std::string> names = allocation_term_names();
  auto unknown = [&](const std::string& f, const std::string& name) {
    const std::string near = did_you_mean(name, names);
    return fail(f, "\"" + excerpt(name) + "\" is not a term or group" + (near.empty() ? "" : " (did you mean " + near + "?)") +
                       "; allowed: a coefficient group (gyro.bias, accelerometer.misalignment, ...), a term (gyro2.bias), autocollimator, "
                       "quantization or noise");
  };
  for (const auto& [name, w] : weights) {
    if (std::find(names.begin(), names.end(), name) == names.end()) return unknown("weights." + name, name);
    if (!(std::isfinite(w) && w > 0.0 && w <= 1e6)) return fail("weights." + name, format_number(w) + "; allowed: above 0, up to 1e6");
  }
  for (const std::string& name : held)
    if (std::find(names.begin(), names.end(), name) == names.end()) return unknown("held", name);
  for (const auto& [name, v] : at_least) {
    if (std::find(names.begin(), names.end(), name) == names.end()) return unknown("at_least." + name, name);
    if (!(std::isfinite(v) && v >= 0.0)) return fail("at_least." + name, format_number(v) + "; allowed: 0 or more (SI)");
  }
  return true;
}

AllocationResult allocate(const AllocateOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("", why);
  BudgetRequest req = options.budget;
  req.spec.correlations.clear();
  const InstrumentSpec& spec = req.spec;
  const bool timed = req.dt_s.has_value();

  // The terms: 60 coefficients, the autocollimator's two angles, and with a data time each kind's
  // quantization and noise scale.
  AllocationResult out;
  std::vector<double> baseline_variance;
  std::vector<std::string> groups;  // per term, as weights and held name them
  for (int i = 0; i < kCoefficientCount; ++i) {
    const TermInfo& info = coefficient_info(i);
    const std::string name = coefficient_name(i);
    const std::string group = std::string(i < kInstrumentsPerKind * kGyroTermCount ? "gyro." : "accelerometer.") + info.group;
    out.terms.push_back({name, info.display_unit, info.display_unit_si, 0.0, spec.one_sigma[i] / info.display_unit_si,
                         weight_of(options.weights, name, group)});
    baseline_variance.push_back(spec.one_sigma[i] * spec.one_sigma[i]);
    groups.push_back(group);
  }
  const int kAzimuth = kCoefficientCount, kZenith = kCoefficientCount + 1;
  for (const auto& [name, sigma] : {std::pair<const char*, double>{"autocollimator.azimuth", spec.autocollimator_azimuth_sigma_rad},
                                    {"autocollimator.zenith", spec.autocollimator_zenith_sigma_rad}}) {
    out.terms.push_back({name, "arcsec", unit::kArcsec, 0.0, sigma / unit::kArcsec, weight_of(options.weights, name, "autocollimator")});
    baseline_variance.push_back(sigma * sigma);
    groups.push_back("autocollimator");
  }
  const int kGyroQ = int(out.terms.size()), kAccelQ = kGyroQ + 1, kGyroN = kGyroQ + 2, kAccelN = kGyroQ + 3, kLabTilt = kGyroQ + 4,
            kLabVibration = kGyroQ + 5;
  if (timed) {
    out.terms.push_back({"gyro.quantization", "pulse", 1.0, 0.0, spec.gyro_quantization_pulses,
                         weight_of(options.weights, "gyro.quantization", "quantization")});
    out.terms.push_back({"accelerometer.quantization", "pulse", 1.0, 0.0, spec.accel_quantization_pulses,
                         weight_of(options.weights, "accelerometer.quantization", "quantization")});
    out.terms.push_back({"gyro.noise", "x the spec's noise", 1.0, 0.0, 1.0, weight_of(options.weights, "gyro.noise", "noise")});
    out.terms.push_back({"accelerometer.noise", "x the spec's noise", 1.0, 0.0, 1.0, weight_of(options.weights, "accelerometer.noise", "noise")});
    baseline_variance.push_back(spec.gyro_quantization_pulses * spec.gyro_quantization_pulses);
    baseline_variance.push_back(spec.accel_quantization_pulses * spec.accel_quantization_pulses);
    baseline_variance.push_back(1.0);
    baseline_variance.push_back(1.0);
    // The laboratory's pier tilt (its angular displacement, and the tilt rate the gyros sense) and its
    // vibration: each a scale on the spectrum's one-sigma, its shape kept.
    out.terms.push_back({"laboratory.tilt", "x the laboratory's tilt", 1.0, 0.0, 1.0, weight_of(options.weights, "laboratory.tilt", "laboratory")});
    out.terms.push_back({"laboratory.vibration", "x the laboratory's vibration", 1.0, 0.0, 1.0,
                         weight_of(options.weights, "laboratory.vibration", "laboratory")});
    baseline_variance.push_back(1.0);
    baseline_variance.push_back(1.0);
    for (const char* g : {"quantization", "quantization", "noise", "noise", "laboratory", "laboratory"}) groups.push_back(g);
  }
  const int n_terms = int(out.terms.size()), n_targets = int(options.targets.size());

  // Each target's variance per unit variance of each term, from the budget's exact sensitivities.
  Problem p;
  p.a = Eigen::MatrixXd::Zero(n_targets, n_terms);
  p.fixed = Eigen::VectorXd::Zero(n_targets);
  p.tau2.resize(n_targets);
  p.tau.resize(n_targets);
  p.worst.assign(std::size_t(n_targets), std::nullopt);
  for (int k = 0; k < n_targets; ++k) {
    const AllocationTarget& t = options.targets[std::size_t(k)];
    p.tau2[k] = t.target_rad * t.target_rad;
    p.tau[k] = t.target_rad;
    if (t.worst_case) {
      // The calibration part's worst case: each element's bound sum_i 3 |J_e,i| sigma_i.
      const BudgetResult r = run_budget_case(req, t.orientation, t.method);
      const AlignmentErrorInputs in = alignment_error_inputs(req, r);
      const std::vector<int> elements = measure_elements(t.measure);
      WorstCase w;
      w.C = Eigen::MatrixXd::Zero(Eigen::Index(elements.size()), n_terms);
      w.fixed = Eigen::VectorXd::Zero(Eigen::Index(elements.size()));
      for (std::size_t j = 0; j < in.calibration.size(); ++j) {
        const PropagationInput& x = in.calibration[j];
        const int term = j < std::size_t(kCoefficientCount) ? int(j)
                         : (x.name.find("zenith") != std::string_view::npos || x.name.find("theta") != std::string_view::npos) ? kZenith
                                                                                                                               : kAzimuth;
        for (std::size_t e = 0; e < elements.size(); ++e) w.C(Eigen::Index(e), term) += 3.0 * std::abs(x.J[9 + elements[e]]);
      }
      p.worst[std::size_t(k)] = std::move(w);
      continue;
    }
    if (t.navigation) {
      // The navigation's final position is linear in the calibration inputs (final_position_per_input);
      // its noise parts (the alignment's and the navigation's) are kept fixed.
      NavigateOptions nav;
      nav.budget = req;
      nav.orientation = t.orientation;
      nav.method = t.method;
      nav.duration_s = t.navigation_time_s;
      nav.output_interval_s = t.navigation_time_s;
      const NavigationResult r = run_navigation(nav);
      const Eigen::MatrixXd& G = r.final_position_per_input;
      const NavigationPoint& end = r.points.back();
      const AlignmentErrorInputs nav_in = alignment_error_inputs(req, r.alignment);
      double total = 0.0, explained = 0.0;
      for (int row = 0; row < 2; ++row) {
        if (!(t.navigation_axes & (1 << row))) continue;
        total += end.position_m[row] * end.position_m[row];
        for (int j = 0; j < int(G.cols()); ++j) {
          const std::string_view name = nav_in.calibration[std::size_t(j)].name;
          const int term = j < kCoefficientCount ? j
                           : (name.find("zenith") != std::string_view::npos || name.find("theta") != std::string_view::npos) ? kZenith
                                                                                                                           : kAzimuth;
          // An entry the alignment cancels (the start's part and the sensor's part equal and opposite,
          // as for the east gyro's bias at rest) is rounding, not a dependence: no target on it.
          if (!(std::abs(G(row, j)) > kCancelled * r.final_position_uncancelled(row, j))) continue;
          p.a(k, term) += G(row, j) * G(row, j);
          explained += G(row, j) * G(row, j) * baseline_variance[std::size_t(term)];
        }
      }
      p.fixed[k] += std::max(total - explained, 0.0);
      continue;
    }
    const BudgetResult r = run_budget_case(req, t.orientation, t.method);
    const AlignmentErrorInputs in = alignment_error_inputs(req, r);
    for (std::size_t j = 0; j < in.calibration.size(); ++j) {
      const PropagationInput& x = in.calibration[j];
      const double a = measure_square_per_unit(x, t.measure);
      if (j < std::size_t(kCoefficientCount)) p.a(k, int(j)) += a;
      else p.a(k, x.name.find("zenith") != std::string_view::npos || x.name.find("theta") != std::string_view::npos ? kZenith : kAzimuth) += a;
    }
    for (const PropagationInput& x : in.time_parts) {
      const double a = measure_square_per_unit(x, t.measure);
      const bool gyro = x.name.rfind("gyro", 0) == 0;
      const bool kind_has_terms = spec.has_instrument_noise(gyro ? InstrumentKind::kGyro : InstrumentKind::kAccelerometer);
      const bool pulse_output = gyro ? spec.gyro_pulse_output : spec.accel_pulse_output;
      if (x.name.find(".quantization") != std::string_view::npos) {
        if (!pulse_output) continue;  // no readout to quantize
        const double per_pulse = 1.0 / (*req.dt_s * std::sqrt(3.0));  // one-sigma pulse rate per pulse of bound
        p.a(k, gyro ? kGyroQ : kAccelQ) += a * per_pulse * per_pulse;
      } else if (x.name.rfind("laboratory.tilt", 0) == 0) {
        p.a(k, kLabTilt) += a * x.size * x.size;  // tilt_E, tilt_N and the tilt rates
      } else if (x.name.rfind("laboratory.vibration", 0) == 0) {
        p.a(k, kLabVibration) += a * x.size * x.size;
      } else if (x.name.find(".noise") != std::string_view::npos && kind_has_terms) {
        p.a(k, gyro ? kGyroN : kAccelN) += a * x.size * x.size;
      } else {
        p.fixed[k] += a * x.size * x.size;  // a noise the spec has no terms for (the spectra's, Table A-1's by default)
      }
    }
  }

  // The variables: terms some target depends on, not held at a zero bound.
  std::vector<double> v = baseline_variance;
  for (int i = 0; i < n_terms; ++i) {
    AllocatedTerm& term = out.terms[std::size_t(i)];
    bool in_worst = false;
    for (const auto& w : p.worst) in_worst = in_worst || (w && w->C.col(i).maxCoeff() > 0.0);
    if (p.a.col(i).maxCoeff() <= 0.0 && !in_worst) {
      term.free = true;
      continue;
    }
    if (std::find_if(options.held.begin(), options.held.end(),
                     [&](const std::string& h) { return h == term.name || h == groups[std::size_t(i)]; }) != options.held.end()) {
      term.held = true;
      continue;
    }
    if (options.at_most_baseline && baseline_variance[std::size_t(i)] <= 0.0) {
      term.at_bound = true;
      v[std::size_t(i)] = 0.0;
      continue;
    }
    p.vars.push_back(i);
  }
  for (int k = 0; k < n_targets; ++k) {
    for (int i = 0; i < n_terms; ++i)
      if (out.terms[std::size_t(i)].free || out.terms[std::size_t(i)].held || out.terms[std::size_t(i)].at_bound) {
        p.fixed[k] += p.a(k, i) * v[std::size_t(i)];
        if (p.worst[std::size_t(k)]) p.worst[std::size_t(k)]->fixed += p.worst[std::size_t(k)]->C.col(i) * std::sqrt(v[std::size_t(i)]);
      }
    if (p.worst[std::size_t(k)]) p.fixed[k] = p.worst[std::size_t(k)]->fixed.squaredNorm();  // its floor, for the check below
    if (p.fixed[k] >= p.tau2[k]) {
      const AllocationTarget& t = options.targets[std::size_t(k)];
      throw AllocationFloorError(std::size_t(k), std::sqrt(p.fixed[k]), "--target", "\"" + excerpt(t.text) + "\" (" + t.orientation.name + ", " + method_name(t.method) + ") cannot be met: what no " +
                                       "allocated term lowers (instrument noise the spec has no terms for" +
                                       std::string(t.navigation ? ", the alignment's and the navigation's noise" : "") +
                                       std::string(options.at_most_baseline ? ", the terms held at zero" : "") +
                                       std::string(options.held.empty() ? "" : ", the terms held at their baseline") + ") already gives " +
                                       (t.navigation ? format_number(std::sqrt(p.fixed[k])) + " m"
                                                     : format_number(std::sqrt(p.fixed[k]) / unit::kArcsec) + " arcsec") +
                                       "; allowed: a target above that floor");
    }
  }
  const int n = int(p.vars.size());
  if (n == 0) throw InputError("--target", "no allocatable term moves these targets; allowed: targets that depend on the instrument");
  p.scale.resize(n);
  p.weight.resize(n);
  const std::size_t nv = static_cast<std::size_t>(n);
  std::vector<double> y(nv), upper(nv), lower(nv), least_variance(nv, 0.0);
  for (int j = 0; j < n; ++j) {
    const int i = p.vars[std::size_t(j)];
    // A feasible start: each variable its share of each target's room, the smallest over the targets.
    double start = std::numeric_limits<double>::infinity();
    for (int k = 0; k < n_targets; ++k) {
      if (p.worst[std::size_t(k)]) {
        const double c = p.worst[std::size_t(k)]->C.col(i).sum();
        const double room = p.tau[k] - std::sqrt(p.fixed[k]);
        if (c > 0.0) start = std::min(start, std::pow(room / (double(n) * c), 2));
      } else if (p.a(k, i) > 0.0) {
        start = std::min(start, (p.tau2[k] - p.fixed[k]) / (double(n) * p.a(k, i)));
      }
    }
    // Every term within what a spec may hold (InstrumentSpec::IsValid), its bound (three one-sigmas, as
    // the allowable spec leaves it) included: its dimension's physical range, an angle (misalignment,
    // autocollimator) up to kMaxMisalignmentRad; with at_most_baseline, its baseline.
    double cap = 1e12;  // a noise scale
    if (i < kCoefficientCount) {
      const Dimension d = coefficient_info(i).dimension;
      cap = (d == dim::kAngle ? kMaxMisalignmentRad : max_quantity_magnitude_si(d)) / 3.0;
    } else if (i == kAzimuth || i == kZenith) {
      cap = kMaxMisalignmentRad / 3.0;
    } else if (i == kGyroQ || i == kAccelQ) {
      cap = max_quantity_magnitude_si(dim::kPulse);
    }
    double top = cap * cap;
    if (options.at_most_baseline) top = std::min(top, baseline_variance[std::size_t(i)]);
    start = std::min(start, top);
    // What technology can reach: the least one-sigma, by term or group.
    double least = 0.0;
    if (auto it = options.at_least.find(out.terms[std::size_t(i)].name); it != options.at_least.end()) least = it->second;
    else if (auto g = options.at_least.find(groups[std::size_t(i)]); g != options.at_least.end()) least = g->second;
    const double least2 = least * least;
    if (least2 > top)
      throw InputError("--at-least", out.terms[std::size_t(i)].name + ": " + format_number(least / out.terms[std::size_t(i)].unit_si) + " " +
                                         out.terms[std::size_t(i)].unit + " is above its upper bound " +
                                         format_number(std::sqrt(top) / out.terms[std::size_t(i)].unit_si) + " " + out.terms[std::size_t(i)].unit +
                                         (options.at_most_baseline ? " (the baseline)" : "") + "; allowed: at most that");
    least_variance[std::size_t(j)] = least2;
    start = std::max(start, least2);
    p.scale[j] = start;
    p.weight[j] = out.terms[std::size_t(i)].weight;
    y[std::size_t(j)] = 0.0;
    lower[std::size_t(j)] = least2 > 0.0 ? std::log(least2 / start) : -200.0;
    upper[std::size_t(j)] = std::log(top / start);
  }
  // With every term at its least, a target still missed is unreachable: named, with that floor.
  for (int k = 0; k < n_targets; ++k) {
    double floor2 = p.fixed[k];
    if (p.worst[std::size_t(k)]) {
      Eigen::VectorXd B = p.worst[std::size_t(k)]->fixed;
      for (int j = 0; j < n; ++j) B += p.worst[std::size_t(k)]->C.col(p.vars[std::size_t(j)]) * std::sqrt(least_variance[std::size_t(j)]);
      floor2 = B.squaredNorm();
    } else {
      for (int j = 0; j < n; ++j) floor2 += p.a(k, p.vars[std::size_t(j)]) * least_variance[std::size_t(j)];
    }
    if (floor2 >= p.tau2[k] && floor2 > p.fixed[k]) {
      const AllocationTarget& t = options.targets[std::size_t(k)];
      throw AllocationFloorError(std::size_t(k), std::sqrt(floor2), "--target",
                                 "\"" + excerpt(t.text) + "\" (" + t.orientation.name + ", " + method_name(t.method) +
                                     ") cannot be met with every term at least what technology reaches (--at-least): that already gives " +
                                     (t.navigation ? format_number(std::sqrt(floor2)) + " m" : format_number(std::sqrt(floor2) / unit::kArcsec) + " arcsec") +
                                     "; allowed: a target above that floor, or smaller --at-least values");
    }
  }
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, unsigned(n));
  nlopt_set_max_objective(opt, objective, &p);
  nlopt_set_lower_bounds(opt, lower.data());
  nlopt_set_upper_bounds(opt, upper.data());
  std::vector<double> tol(static_cast<std::size_t>(n_targets), 1e-12);
  nlopt_add_inequality_mconstraint(opt, unsigned(n_targets), constraints, &p, tol.data());
  nlopt_set_xtol_rel(opt, 1e-13);
  nlopt_set_ftol_rel(opt, 1e-15);
  nlopt_set_maxeval(opt, 20000);
  double f = 0.0;
  const nlopt_result status = nlopt_optimize(opt, y.data(), &f);
  nlopt_destroy(opt);
  // NLOPT_ROUNDOFF_LIMITED: the last steps were lost in rounding, the point is kept if it meets the
  // targets (checked below, as every optimum is).
  if (status < 0 && status != NLOPT_ROUNDOFF_LIMITED)
    throw GeometryError("allocate: the optimiser failed (NLopt status " + std::to_string(int(status)) + ")");
  out.iterations = p.evaluations;
  for (int j = 0; j < n; ++j) v[std::size_t(p.vars[std::size_t(j)])] = p.scale[j] * std::exp(y[std::size_t(j)]);

  // The targets at the optimum, the multipliers (least squares on the stationarity condition over the
  // binding targets, non-negative by dropping the most negative), and the KKT residuals.
  // The constraints and their gradients (targets x variables) at the optimum, by the optimiser's own function.
  std::vector<double> c(static_cast<std::size_t>(n_targets)), dc(static_cast<std::size_t>(n_targets) * nv);
  constraints(unsigned(n_targets), c.data(), unsigned(n), y.data(), dc.data(), &p);
  auto grad_of = [&](int k, int j) { return dc[std::size_t(k) * nv + std::size_t(j)]; };
  for (int k = 0; k < n_targets; ++k) {
    AllocatedTarget t;
    t.target = options.targets[std::size_t(k)];
    t.value_rad = p.worst[std::size_t(k)] ? (c[std::size_t(k)] + 1.0) * p.tau[k] : std::sqrt((c[std::size_t(k)] + 1.0) * p.tau2[k]);
    t.fixed_rad = std::sqrt(p.fixed[k]);
    t.binding = std::abs(c[std::size_t(k)]) < 1e-6;
    out.targets.push_back(t);
    out.feasibility = std::max(out.feasibility, c[std::size_t(k)]);
  }
  if (status == NLOPT_ROUNDOFF_LIMITED && out.feasibility > 1e-6)
    throw GeometryError("allocate: the optimiser stopped on rounding " + format_number(out.feasibility, 3) + " above a target (NLopt status -4)");
  std::vector<int> interior;
  for (int j = 0; j < n; ++j)
    if (y[std::size_t(j)] >= upper[std::size_t(j)] - 1e-9) out.terms[std::size_t(p.vars[std::size_t(j)])].at_bound = true;
    else if (least_variance[std::size_t(j)] > 0.0 && y[std::size_t(j)] <= lower[std::size_t(j)] + 1e-9) out.terms[std::size_t(p.vars[std::size_t(j)])].at_least = true;
    else interior.push_back(j);
  std::vector<int> active;
  for (int k = 0; k < n_targets; ++k)
    if (out.targets[std::size_t(k)].binding) active.push_back(k);
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(n_targets);
  while (!active.empty() && !interior.empty()) {
    Eigen::MatrixXd G(interior.size(), active.size());
    for (std::size_t r = 0; r < interior.size(); ++r) {
      const int j = interior[r];
      for (std::size_t q = 0; q < active.size(); ++q) G(Eigen::Index(r), Eigen::Index(q)) = grad_of(active[q], j) / (0.5 * p.weight[j]);
    }
    const Eigen::VectorXd l = G.colPivHouseholderQr().solve(Eigen::VectorXd::Ones(Eigen::Index(interior.size())));
    Eigen::Index worst;
    if (l.minCoeff(&worst) >= 0.0) {
      for (std::size_t q = 0; q < active.size(); ++q) lambda[active[q]] = l[Eigen::Index(q)];
      break;
    }
    active.erase(active.begin() + worst);
  }
  for (int j : interior) {
    double s = 0.0;
    for (int k = 0; k < n_targets; ++k) s += lambda[k] * grad_of(k, j);
    out.stationarity = std::max(out.stationarity, std::abs(1.0 - s / (0.5 * p.weight[j])));
  }
  for (int k = 0; k < n_targets; ++k) {
    out.targets[std::size_t(k)].multiplier = lambda[k];
    out.complementarity = std::max(out.complementarity, std::abs(lambda[k] * c[std::size_t(k)]));
  }

  // The terms, the spec and the laboratory.
  out.spec = spec;
  out.laboratory = req.spectra;
  for (int i = 0; i < n_terms; ++i) {
    AllocatedTerm& t = out.terms[std::size_t(i)];
    const double sigma = std::sqrt(v[std::size_t(i)]);
    t.allowed = sigma / t.unit_si;
    if (!t.free && !t.held && t.baseline > 0.0) out.objective += t.weight * std::log(t.allowed / t.baseline);
    if (i < kCoefficientCount) {
      out.spec.one_sigma[i] = sigma;
      out.spec.bound_given[std::size_t(i)] = false;
    } else if (i == kAzimuth) {
      out.spec.autocollimator_azimuth_sigma_rad = sigma;
      out.spec.autocollimator_azimuth_bound_given = false;
    } else if (i == kZenith) {
      out.spec.autocollimator_zenith_sigma_rad = sigma;
      out.spec.autocollimator_zenith_bound_given = false;
    } else if (i == kGyroQ) {
      out.spec.gyro_quantization_pulses = sigma;
    } else if (i == kAccelQ) {
      out.spec.accel_quantization_pulses = sigma;
    } else if (i == kGyroN || i == kAccelN) {
      for (int k = i == kGyroN ? 0 : 3, e = k + 3; k < e; ++k) {
        DatasheetNoise& d = out.spec.noise[std::size_t(k)];
        d.random_walk *= sigma;
        d.bias_instability *= sigma;
        d.rate_random_walk *= sigma;
        d.quantization *= sigma;
      }
    } else if (i == kLabTilt) {
      out.laboratory.angular_displacement = req.spectra.angular_displacement.scaled(sigma * sigma);
    } else if (i == kLabVibration) {
      out.laboratory.environment_acceleration = req.spectra.environment_acceleration.scaled(sigma * sigma);
    }
  }
  out.spec.name = spec.name + " (allocated)";
  return out;
}

}  // namespace isu
