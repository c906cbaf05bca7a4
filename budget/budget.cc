#include "budget/budget.h"

#include <cmath>
#include <cstdio>

#include "models/enum_names.h"
#include "models/input_error.h"
#include "models/units.h"

namespace isu {
namespace {

using Vec18 = Eigen::Matrix<double, 18, 1>;

SizeDisplay display(double si, const TermInfo& info) {
  SizeDisplay d;
  d.value = si / info.display_unit_si;
  if (std::string_view(info.display_unit) != "1") d.unit = info.display_unit;
  return d;
}

SizeDisplay display_arcsec(double rad) { return {rad / unit::kArcsec, "arcsec", "", 0.0}; }

// The 18 rows (dT, then dT T^t) per unit of each component input, times the components'
// sensitivity to each of `m` inputs: 18 x m, one small product per case instead of one per input.
// Only level and gyrocompass alignment read the components: 6 inputs, a fixed-size product.
template <int M>
Eigen::Matrix<double, 18, M> stack_through_components(const AlignmentSensitivity& s, const Eigen::Matrix<double, 6, M>& J_x) {
  const Eigen::Matrix<double, 9, 6> dT = s.J_dT_dx, dTTt = s.J_dTTt_dx;
  Eigen::Matrix<double, 18, M> out;
  out.template topRows<9>().noalias() = dT.lazyProduct(J_x);  // small: coefficient-wise beats blocked
  out.template bottomRows<9>().noalias() = dTTt.lazyProduct(J_x);
  return out;
}

// Inputs of the calibration-error blocks: every coefficient (through the component
// errors) and, for level alignment, the mirror azimuth; for mirror alignment the four
// autocollimator angles. Built once with both sizes: the one-sigma inputs and the bound inputs
// differ only in size, so they share the names and the sensitivity columns.
struct CalibrationInputs {
  std::vector<PropagationInput> one_sigma, bounds;
  void add(PropagationInput p, double sigma, double bound, SizeDisplay (*shown)(double, int), int info) {
    p.size = sigma;
    p.display = shown(sigma, info);
    one_sigma.push_back(p);
    p.size = bound;
    p.display = shown(bound, info);
    bounds.push_back(std::move(p));
  }
};

SizeDisplay shown_arcsec(double rad, int) { return display_arcsec(rad); }
SizeDisplay shown_coefficient(double si, int i) { return display(si, coefficient_info(i)); }

CalibrationInputs calibration_inputs(const BudgetRequest& req, const BudgetResult& r) {
  CalibrationInputs in;
  const InstrumentSpec& spec = req.spec;
  const auto& s = r.sensitivity;
  if (r.method == Method::kMirror) {
    const char* names[4] = {"autocollimator.alpha1", "autocollimator.theta1", "autocollimator.alpha2", "autocollimator.theta2"};
    for (int k = 0; k < 4; ++k) {
      PropagationInput p;
      p.name = names[k];
      p.J << s.J_dT_dx.col(k), s.J_dTTt_dx.col(k);
      const bool az = k % 2 == 0;
      in.add(p, az ? spec.autocollimator_azimuth_sigma_rad : spec.autocollimator_zenith_sigma_rad,
             az ? spec.autocollimator_azimuth_bound() : spec.autocollimator_zenith_bound(), shown_arcsec, 0);
    }
    return in;
  }
  in.one_sigma.reserve(kCoefficientCount + 1);
  in.bounds.reserve(kCoefficientCount + 1);
  const Eigen::Matrix<double, 18, kCoefficientCount> J = stack_through_components(s, r.components.J_x_dcoef);
  // A coefficient that moves no output (a gyro's, in level alignment) adds exact zeros to every
  // sum and never shows as a contributor: left out, unless correlations index the inputs by
  // coefficient (calibration_covariance).
  const bool keep_all = !spec.correlations.empty();
  for (int i = 0; i < kCoefficientCount; ++i) {
    if (!keep_all && (J.col(i).array() == 0.0).all()) continue;
    PropagationInput p;
    p.name = coefficient_name_view(i);
    p.J = J.col(i);
    in.add(p, spec.one_sigma[i], spec.effective_bound(i), shown_coefficient, i);
  }
  if (r.method == Method::kLevel) {
    PropagationInput p;
    p.name = "autocollimator.azimuth";
    p.J.head<9>() = s.J_dT_dalpha;
    p.J.tail<9>() = s.J_dTTt_dalpha;
    in.add(p, spec.autocollimator_azimuth_sigma_rad, spec.autocollimator_azimuth_bound(), shown_arcsec, 0);
  }
  return in;
}

Eigen::MatrixXd calibration_covariance(const BudgetRequest& req, const std::vector<PropagationInput>& inputs, Method m) {
  if (m == Method::kMirror || req.spec.correlations.empty()) return {};
  const int n = int(inputs.size());
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(n, n);
  cov.topLeftCorner(kCoefficientCount, kCoefficientCount) = req.spec.coefficient_covariance();
  for (int i = kCoefficientCount; i < n; ++i) cov(i, i) = inputs[std::size_t(i)].size * inputs[std::size_t(i)].size;
  return cov;
}

std::vector<PropagationInput> quantization_inputs(const BudgetRequest& req, const BudgetResult& r, double dt_s) {
  std::vector<PropagationInput> in;
  const Eigen::Matrix<double, 18, 6> J = stack_through_components(r.sensitivity, r.components.J_x_dpulse_rate);
  for (int k = 0; k < 6; ++k) {
    const bool gyro = k < 3;
    if (r.method == Method::kLevel && gyro) continue;
    PropagationInput p;
    static const char* const names[6] = {"gyro1.quantization", "gyro2.quantization", "gyro3.quantization",
                                         "accelerometer1.quantization", "accelerometer2.quantization", "accelerometer3.quantization"};
    p.name = names[k];
    const double pulses = gyro ? req.spec.gyro_quantization_pulses : req.spec.accel_quantization_pulses;
    p.size = pulses / dt_s;  // pulse-rate error bound, pulses/s
    p.display = {pulses, "pulse", "", dt_s};
    p.J = J.col(k);
    in.push_back(p);
  }
  return in;
}

// The component errors from their sensitivities `J_x_in` (6 x m) to inputs of size `sizes`:
// worst case sum |J| size, one-sigma the root of the diagonal of J C J^t (C = diag(size^2)
// for independent inputs, so a sum of squares with no m x m product).
template <int M>
ComponentErrors component_errors(const Eigen::Matrix<double, 6, M>& J_x_in, const Eigen::Matrix<double, M, 1>& sizes, bool worst,
                                 const Eigen::MatrixXd& covariance) {
  ComponentErrors c;
  Eigen::Matrix<double, 6, 1> v;
  if (worst) v.noalias() = J_x_in.cwiseAbs() * sizes;
  else if (covariance.size() == 0) v.noalias() = J_x_in.cwiseAbs2() * sizes.cwiseAbs2();
  else v = (J_x_in * covariance).cwiseProduct(J_x_in).rowwise().sum();
  v = v.cwiseMax(0.0);
  if (!worst) v = v.cwiseSqrt();
  c.g = v.head<3>();
  c.w = v.tail<3>();
  return c;
}

LinearizationCheck linearization_check(const BudgetResult& r, const ComponentErrors& bounds, double alpha_bound) {
  const int n = r.geometry.input_count();
  using Inputs = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 6, 1>;  // at most 6, in place
  Inputs b(n);
  if (n == 4) b = bounds.mirror_rad;
  else b << bounds.g, bounds.w;
  if (r.method == Method::kLevel) b.tail<3>().setZero();
  const bool use_alpha = r.method == Method::kLevel && alpha_bound > 0.0;
  const int bits = n + (use_alpha ? 1 : 0);
  LinearizationCheck best;
  best.x = Eigen::VectorXd::Zero(n);
  // The total rotation reads only (dT T^t)12, 13 and 23: rows 1, 2 and 5 of the 9.
  const int rows[3] = {1, 2, 5};
  // Flipping the sign of an input whose bound is zero changes nothing (level alignment's gyro
  // components, a zero autocollimator bound): those patterns repeat an earlier one exactly and,
  // with the strict comparison below, can never be chosen. Skip them.
  int zero_bits = 0;
  for (int k = 0; k < n; ++k)
    if (b[k] == 0.0) zero_bits |= 1 << k;
  for (int pattern = 0; pattern < (1 << bits); ++pattern) {
    if (pattern & zero_bits) continue;
    Inputs x(n);
    for (int k = 0; k < n; ++k) x[k] = (pattern >> k & 1) ? -b[k] : b[k];
    const double da = use_alpha ? ((pattern >> n & 1) ? -alpha_bound : alpha_bound) : 0.0;
    double v[3];
    for (int i = 0; i < 3; ++i) {
      double sum = 0.0;
      for (int k = 0; k < n; ++k) sum += r.sensitivity.J_dTTt_dx(rows[i], k) * x[k];
      v[i] = sum + r.sensitivity.J_dTTt_dalpha[rows[i]] * da;
    }
    const double lin = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);  // total_rotation of those three
    if (lin > best.linear_total_rotation_rad || pattern == 0) {
      best.linear_total_rotation_rad = lin;
      best.x = x;
      best.dalpha_rad = da;
    }
  }
  best.exact_total_rotation_rad =
      exact_rotation_angle(r.geometry.T_true, computed_alignment(r.geometry, best.x, best.dalpha_rad));
  return best;
}

ErrorBlock combine_one_sigma(const std::vector<const ErrorBlock*>& parts) {
  ErrorBlock c;
  for (const ErrorBlock* b : parts) {
    c.dT += b->dT.cwiseProduct(b->dT);
    c.dTTt += b->dTTt.cwiseProduct(b->dTTt);
  }
  c.dT = c.dT.cwiseSqrt();
  c.dTTt = c.dTTt.cwiseSqrt();
  c.cone = cone_angles(c.dTTt);
  c.total = total_rotation(c.dTTt);
  return c;
}

}  // namespace

bool BudgetRequest::IsValid(std::string* why) const {
  auto fail = [&](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  try {
    validate(earth, "BudgetRequest.earth.latitude_rad", "BudgetRequest.earth.gravity_m_s2", "BudgetRequest.earth.earth_rate_rad_s");
  } catch (const InputError& e) {
    return fail(e.what());
  }
  for (std::size_t i = 0; i < orientations.size(); ++i)
    if (const std::string bad = rotation_defect(orientations[i].T_earth_from_body); !bad.empty())
      return fail("BudgetRequest.orientations[" + std::to_string(i) + "] (" + excerpt(orientations[i].name) + "): " + bad);
  if (!spec.IsValid(why, "BudgetRequest.spec.")) return false;
  if (const std::string conflict = noise_source_conflict(spec, spectra); !conflict.empty()) return fail("BudgetRequest.spectra: " + conflict);
  if (dt_s && !(*dt_s >= kMinDataTimeS && *dt_s <= kMaxDataTimeS))
    return fail("BudgetRequest.dt_s: " + format_number(*dt_s) + " s; allowed: from " + format_number(kMinDataTimeS) + " s to " +
                format_number(kMaxDataTimeS) + " s (0.001 to 1e6 minutes)");
  return true;
}

namespace {

// One case of a request already validated.
// `components`: the orientation's component sensitivities, which every method shares.
BudgetResult compute_budget_case(const BudgetRequest& req, const Orientation& orientation, Method method,
                                 const NoiseVariances* noise, const ComponentSensitivity& components) {
  BudgetResult r;
  r.orientation = orientation;
  r.method = method;
  r.latitude_deg = req.earth.latitude_rad / unit::kDeg;
  r.geometry = make_alignment_geometry(method, orientation.T_earth_from_body, req.earth, req.aids,
                                       req.spec.mirror1_body, req.spec.mirror2_body);
  r.sensitivity = alignment_sensitivity(r.geometry);
  r.components = components;

  const CalibrationInputs both = calibration_inputs(req, r);
  for (bool bounds : {false, true}) {
    const std::vector<PropagationInput>& inputs = bounds ? both.bounds : both.one_sigma;
    const Eigen::MatrixXd cov = bounds ? Eigen::MatrixXd() : calibration_covariance(req, inputs, method);
    ErrorBlock block = bounds ? propagate_worst_case(inputs) : propagate_one_sigma(inputs, cov);
    if (const auto map = attitude_error_map(orientation.T_earth_from_body)) {
      if (bounds) r.attitude_worst_case = attitude_worst_case(inputs, *map);
      else r.attitude_one_sigma = attitude_one_sigma(inputs, cov, *map);
    }
    ComponentErrors comps;
    if (method == Method::kMirror) {
      for (int k = 0; k < 4; ++k) comps.mirror_rad[k] = inputs[std::size_t(k)].size;
    }
    {
      Eigen::Matrix<double, kCoefficientCount, 1> sizes;
      for (int i = 0; i < kCoefficientCount; ++i) sizes[i] = bounds ? req.spec.effective_bound(i) : req.spec.one_sigma[i];
      const Eigen::MatrixXd ccov = (!bounds && !req.spec.correlations.empty()) ? req.spec.coefficient_covariance() : Eigen::MatrixXd();
      const ComponentErrors c = component_errors(r.components.J_x_dcoef, sizes, bounds, ccov);
      comps.g = c.g;
      comps.w = c.w;
      if (method == Method::kLevel) comps.w.setZero();  // level alignment uses no gyro
    }
    if (bounds) {
      r.worst_case = std::move(block);
      r.worst_case_components = comps;
    } else {
      r.one_sigma = std::move(block);
      r.one_sigma_components = comps;
    }
  }
  if (req.dt_s) add_time_parts(req, r, *req.dt_s, noise ? *noise : noise_variances(req, *req.dt_s));
  const double alpha_bound = method == Method::kLevel ? req.spec.autocollimator_azimuth_bound() : 0.0;
  r.check = linearization_check(r, r.worst_case_components, alpha_bound);
  return r;
}

}  // namespace

bool BudgetResult::linearization_breaks_down() const {
  const double lin = check.linear_total_rotation_rad, exact = check.exact_total_rotation_rad;
  // Both at round-off (a spec of noise terms only has no worst-case inputs: 6e-17 against 0).
  if (std::max(std::abs(lin), std::abs(exact)) < 1e-12) return false;
  return std::abs(exact - lin) > kLinearizationTolerance * std::max(std::abs(lin), std::abs(exact));
}

bool BudgetResult::beyond_first_order() const { return (combined ? combined->total : one_sigma.total) > kFirstOrderLimitRad; }

void add_time_parts(const BudgetRequest& req, BudgetResult& r, double dt_s, const NoiseVariances& v) {
  r.quantization.reset();
  r.quantization_attainable.reset();
  r.quantization_one_sigma.reset();
  r.noise.reset();
  r.combined.reset();
  if (r.method == Method::kMirror) return;  // mirror alignment reads no inertial instrument
  auto inputs = quantization_inputs(req, r, dt_s);
  r.quantization = propagate_worst_case(inputs);
  r.quantization_attainable = attainable_worst_case(inputs);
  Eigen::Matrix<double, 6, 1> sizes;
  sizes << Eigen::Vector3d::Constant(req.spec.gyro_quantization_pulses / dt_s),
      Eigen::Vector3d::Constant(req.spec.accel_quantization_pulses / dt_s);
  r.quantization_components = component_errors(r.components.J_x_dpulse_rate, sizes, true, {});
  if (r.method == Method::kLevel) r.quantization_components.w.setZero();
  // Each readout error uniform within +-bound: one-sigma bound / sqrt(3), independent.
  for (auto& p : inputs) p.size /= std::sqrt(3.0);
  r.quantization_one_sigma = propagate_one_sigma(inputs, {});
  r.noise = propagate_one_sigma(noise_inputs(req, r, v), {});
  r.combined = combine_one_sigma({&r.one_sigma, &*r.quantization_one_sigma, &*r.noise});
}

const NoiseVariances& NoiseVarianceCache::at(double dt_s) {
  auto it = cache_.find(dt_s);
  if (it == cache_.end()) it = cache_.emplace(dt_s, noise_variances(request_, dt_s)).first;
  return it->second;
}

const char* measure_name(ErrorMeasure m) {
  switch (m) {
    case ErrorMeasure::kAzimuth: return "azimuth";
    case ErrorMeasure::kLevel: return "level";
    case ErrorMeasure::kUp: return "up";
    case ErrorMeasure::kEast: return "east";
    case ErrorMeasure::kNorth: return "north";
    case ErrorMeasure::kTotal: return "total";
  }
  return "?";
}

ErrorMeasure parse_measure(const std::string& name, const std::string& field) {
  return parse_enum<ErrorMeasure>(name, field,
                                  {ErrorMeasure::kAzimuth, ErrorMeasure::kLevel, ErrorMeasure::kUp, ErrorMeasure::kEast,
                                   ErrorMeasure::kNorth, ErrorMeasure::kTotal},
                                  measure_name);
}

BudgetTarget parse_budget_target(const std::string& text, const std::string& field) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError(field, "\"" + excerpt(text) + "\": expected MEASURE=VALUE, e.g. azimuth=1mrad or level=20arcsec; "
                            "allowed measures: azimuth, level, up, east, north, total");
  BudgetTarget t;
  t.text = text;
  t.measure = parse_measure(text.substr(0, eq), field);
  t.target_rad = parse_quantity(text.substr(eq + 1), dim::kAngle, field, "1 mrad, 20 arcsec");
  if (!(t.target_rad > 0.0))
    throw InputError(field, "\"" + excerpt(text) + "\": the target must be an angle above 0; allowed: e.g. azimuth=1mrad");
  return t;
}

double measure_value(const ErrorBlock& b, ErrorMeasure m) {
  switch (m) {
    case ErrorMeasure::kAzimuth: return std::abs(b.dTTt(1, 2));  // (dT T^t)23: the rotation about up
    case ErrorMeasure::kLevel:
    case ErrorMeasure::kUp: return b.cone.up;
    case ErrorMeasure::kEast: return b.cone.east;
    case ErrorMeasure::kNorth: return b.cone.north;
    case ErrorMeasure::kTotal: return b.total;
  }
  return 0.0;
}

TargetAnswer time_to_target(const BudgetRequest& req, const BudgetResult& base, ErrorMeasure m, double target,
                            NoiseVarianceCache& cache) {
  TargetAnswer a;
  a.measure = m;
  a.target_rad = target;
  a.calibration_rad = measure_value(base.one_sigma, m);
  if (base.method == Method::kMirror) {
    // No inertial instrument is read: the data time changes nothing.
    if (a.calibration_rad <= target) a.dt_s = kMinDataTimeS;
    else a.reason = "mirror alignment reads no inertial instrument, and its autocollimator part alone exceeds the target";
    a.floor_rad = a.calibration_rad;
    return a;
  }
  if (a.calibration_rad > target) {
    a.floor_rad = a.calibration_rad;
    a.reason = "the calibration-error part alone exceeds the target, and no data time lowers it";
    return a;
  }
  BudgetResult r = base;
  const auto combined = [&](double log_dt) {
    const double dt = std::exp(log_dt);
    add_time_parts(req, r, dt, cache.at(dt));
    return measure_value(*r.combined, m);
  };
  const double lo = std::log(kMinDataTimeS), hi = std::log(kMaxDataTimeS);
  constexpr int kSteps = 160;  // about 7 points per factor of 2.7 in dt
  a.floor_rad = std::numeric_limits<double>::infinity();
  double prev = lo;
  for (int i = 0; i <= kSteps; ++i) {
    const double x = lo + (hi - lo) * i / kSteps, v = combined(x);
    if (v < a.floor_rad) {
      a.floor_rad = v;
      a.floor_dt_s = std::exp(x);
    }
    if (v <= target) {
      if (i == 0) {
        a.dt_s = kMinDataTimeS;
        return a;
      }
      double l = prev, h = x;  // combined(l) > target >= combined(h)
      for (int k = 0; k < 50; ++k) {
        const double mid = 0.5 * (l + h);
        (combined(mid) <= target ? h : l) = mid;
      }
      a.dt_s = std::exp(h);
      return a;
    }
    prev = x;
  }
  a.reason = "the noise and quantization parts never fall far enough: the least combined value is at the data time given as the floor "
             "(a random walk or bias instability grows with longer data)";
  return a;
}

std::vector<TargetAnswer> time_to_target(const BudgetRequest& req, const std::vector<BudgetResult>& results, const BudgetTarget& t,
                                         NoiseVarianceCache& cache) {
  std::vector<TargetAnswer> out;
  out.reserve(results.size());
  for (const auto& r : results) out.push_back(time_to_target(req, r, t.measure, t.target_rad, cache));
  return out;
}

AlignmentErrorInputs alignment_error_inputs(const BudgetRequest& req, const BudgetResult& r) {
  AlignmentErrorInputs out;
  // Every coefficient in flat order, so that a caller indexes them as the spec does; mirror alignment
  // reads no instrument, and its coefficients' columns are zero.
  Eigen::Matrix<double, 18, kCoefficientCount> J = Eigen::Matrix<double, 18, kCoefficientCount>::Zero();
  if (r.method != Method::kMirror) J = stack_through_components(r.sensitivity, r.components.J_x_dcoef);
  out.calibration.reserve(kCoefficientCount + 4);
  for (int i = 0; i < kCoefficientCount; ++i) {
    PropagationInput p;
    p.name = coefficient_name_view(i);
    p.J = J.col(i);
    p.size = req.spec.one_sigma[i];
    p.display = shown_coefficient(p.size, i);
    out.calibration.push_back(p);
  }
  for (const PropagationInput& p : calibration_inputs(req, r).one_sigma)
    if (p.name.rfind("autocollimator.", 0) == 0) out.calibration.push_back(p);
  const int n = int(out.calibration.size());
  out.calibration_covariance = Eigen::MatrixXd::Zero(n, n);
  out.calibration_covariance.topLeftCorner(kCoefficientCount, kCoefficientCount) = req.spec.coefficient_covariance();
  for (int i = kCoefficientCount; i < n; ++i) out.calibration_covariance(i, i) = std::pow(out.calibration[std::size_t(i)].size, 2);
  if (req.dt_s && r.method != Method::kMirror) {
    out.time_parts = quantization_inputs(req, r, *req.dt_s);
    for (auto& p : out.time_parts) p.size /= std::sqrt(3.0);  // uniform within its bound, as add_time_parts takes it
    for (auto& p : noise_inputs(req, r, noise_variances(req, *req.dt_s))) out.time_parts.push_back(std::move(p));
  }
  return out;
}

BudgetResult run_budget_case(const BudgetRequest& req, const Orientation& orientation, Method method) {
  if (std::string why; !req.IsValid(&why)) throw InputError("", why);
  if (const std::string bad = rotation_defect(orientation.T_earth_from_body); !bad.empty())
    throw InputError("run_budget_case: orientation (" + excerpt(orientation.name) + ")", bad);
  return compute_budget_case(req, orientation, method, nullptr,
                             component_sensitivity(req.spec, orientation.T_earth_from_body, req.earth));
}

std::vector<BudgetResult> run_budget(const BudgetRequest& request) {
  if (std::string why; !request.IsValid(&why)) throw InputError("", why);  // once, for every case
  std::vector<BudgetResult> out;
  out.reserve(request.orientations.size() * request.methods.size());
  // The noise variances do not depend on the orientation: once for every case.
  std::optional<NoiseVariances> noise;
  if (request.dt_s) noise = noise_variances(request, *request.dt_s);
  for (const auto& o : request.orientations) {
    // The components' sensitivities depend on the orientation, not on the method: once for all.
    const ComponentSensitivity components = component_sensitivity(request.spec, o.T_earth_from_body, request.earth);
    for (Method m : request.methods) out.push_back(compute_budget_case(request, o, m, noise ? &*noise : nullptr, components));
  }
  return out;
}

}  // namespace isu
