#include "navigate/navigation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "budget/attitude_errors.h"
#include "budget/sensitivity.h"
#include "models/enum_names.h"
#include "models/input_error.h"
#include "models/units.h"
#include "navigate/rest_error_model.h"
#include "navigate/van_loan.h"

namespace isu {
namespace {

using namespace nav_state;

constexpr double kMaxDurationS = 30.0 * 86400.0;
constexpr double kMinTimeS = 1e-3;

// (dT·Tᵀ)_12, _13, _23 of an input to the budget's attitude error in UEN ([φ×] = dT·Tᵀ), then to the
// phi-angle error of the navigation in NED: the computed frame is (I + [φ×]) T = (I - [ψ×]) T, ψ = -φ.
Eigen::Matrix3d psi_ned_from_skew_elements() {
  Eigen::Matrix3d S;  // φ_UEN from (e12, e13, e23): φ_U = -e23, φ_E = e13, φ_N = -e12
  S << 0, 0, -1, 0, 1, 0, -1, 0, 0;
  return -ned_from_uen() * S;
}

Eigen::Vector3d skew_elements(const PropagationInput& in) { return {in.J[9 + 1], in.J[9 + 2], in.J[9 + 5]}; }

// The datasheet terms of instrument k as the error model takes them. A flicker bias instability
// (no correlation time) is taken as a first-order Markov process of the same Allan floor whose
// correlation time is the navigation's duration: over the run it is a slowly wandering bias, as a
// flicker process is on that time scale (a note says so).
std::array<InstrumentNavNoise, 6> instrument_noise(const InstrumentSpec& spec, double duration_s, bool* flicker) {
  std::array<InstrumentNavNoise, 6> out{};
  *flicker = false;
  for (int k = 0; k < 6; ++k) {
    const DatasheetNoise& d = spec.noise[std::size_t(k)];
    InstrumentNavNoise& q = out[std::size_t(k)];
    q.white = d.random_walk;
    q.random_walk = d.rate_random_walk;
    if (d.bias_instability > 0.0) {
      q.markov_sigma = kMarkovSigmaPerBiasInstability * d.bias_instability;
      q.markov_tau_s = d.bias_instability_correlation_time_s > 0.0 ? d.bias_instability_correlation_time_s : duration_s;
      if (d.bias_instability_correlation_time_s <= 0.0) *flicker = true;
    }
  }
  return out;
}

std::string instrument_name(int k) {
  return std::string(k < 3 ? "gyro" : "accelerometer").append(std::to_string(k % 3 + 1));
}

NavigationPoint point_at(double t, const Eigen::MatrixXd& P, const std::optional<Eigen::Matrix3d>& attitude_map) {
  NavigationPoint p;
  p.t_s = t;
  const Eigen::VectorXd d = P.diagonal().cwiseMax(0.0);
  for (int i = 0; i < 3; ++i) {
    p.attitude_ned_rad[i] = std::sqrt(d[kAttitude + i]);
    p.velocity_m_s[i] = std::sqrt(d[kVelocity + i]);
    p.position_m[i] = std::sqrt(d[kPosition + i]);
  }
  p.horizontal_m = std::hypot(p.position_m[0], p.position_m[1]);
  p.cep50_m = circular_error_probable(P.block<2, 2>(kPosition, kPosition));
  if (attitude_map) {
    const Eigen::Matrix3d A = *attitude_map * P.block<3, 3>(kAttitude, kAttitude) * attitude_map->transpose();
    p.attitude = AttitudeAngles{std::sqrt(std::max(A(0, 0), 0.0)), std::sqrt(std::max(A(1, 1), 0.0)),
                                std::sqrt(std::max(A(2, 2), 0.0))};
  }
  return p;
}

// One output interval's transition and noise, composed of equal steps of at most `step_s`.
DiscreteStep interval_step(const RestErrorModel& m, double interval_s, double step_s) {
  const int steps = std::max(1, int(std::ceil(interval_s / step_s - 1e-9)));
  const DiscreteStep one = van_loan_step(m.F, m.Qc, interval_s / steps);
  DiscreteStep out = one;
  for (int i = 1; i < steps; ++i) {
    out.Qd = one.Phi * out.Qd * one.Phi.transpose() + one.Qd;
    out.Phi = one.Phi * out.Phi;
  }
  return out;
}

// The noise accumulated over `k` equal steps, sum_{j<k} Phi^j Qd Phi^jT, and Phi^k, by binary doubling
// (2 log2 k products instead of k).
DiscreteStep repeated(const DiscreteStep& step, long k) {
  const Eigen::Index n = step.Phi.rows();
  DiscreteStep total{Eigen::MatrixXd::Identity(n, n), Eigen::MatrixXd::Zero(n, n)};
  DiscreteStep block = step;
  for (; k > 0; k >>= 1) {
    if (k & 1) {
      total.Qd = block.Qd + block.Phi * total.Qd * block.Phi.transpose();
      total.Phi = block.Phi * total.Phi;
    }
    if (k > 1) {
      block.Qd = block.Qd + block.Phi * block.Qd * block.Phi.transpose();
      block.Phi = block.Phi * block.Phi;
    }
  }
  return total;
}

// What every result says of its model.
void add_common_notes(const NavigateOptions& options, bool flicker, NavigationResult& out) {
  const BudgetRequest& req = options.budget;
  out.notes.push_back(std::string("initial attitude: ") +
                      (options.initial == InitialAttitude::kAligned ? "the alignment's, correlated with the sensor errors that caused it"
                       : options.initial == InitialAttitude::kPerfect ? "none (a perfect alignment)"
                                                                      : "the alignment's one-sigmas, uncorrelated with the sensor errors"));
  if (!req.dt_s && options.method != Method::kMirror && options.initial != InitialAttitude::kPerfect)
    out.notes.push_back("no alignment data time (--dt): the alignment's noise and quantization are left out; its calibration part only");
  if (!req.spec.has_instrument_noise())
    out.notes.push_back("the spec has no datasheet noise terms: the navigation's sensor noise is left out (calibration errors only)");
  if (flicker)
    out.notes.push_back("a flicker bias instability is taken as first-order Markov with the same Allan floor (sigma = 1.076 B) and "
                        "the duration as its correlation time");
  if (options.vertical == VerticalChannel::kDamped) out.notes.push_back("damped vertical channel: the barometric altitude is taken as error-free");
  out.notes.push_back(options.trajectory ? "the navigation's sensor quantization is left out"
                                          : "the navigation's sensor quantization is left out; the body stays at rest at its alignment site");
}

// Along a trajectory: per interval between samples, the kinematics at its middle (velocity from the
// positions, acceleration from the neighbouring intervals, attitude and body rate from the attitudes),
// the sensor errors a calibration error makes there (sensor_error_sensitivity), the error model and
// its Van Loan step over the active states. The calibration inputs are carried by M = d(states)/d(inputs),
// whose constant-error rows are set to each interval's sensor sensitivities before its step, so that the
// covariance is M Cc M^T plus the noise parts, and each input's contribution is exact.
void propagate_along_trajectory(const NavigateOptions& o, const AlignmentErrorInputs& inputs, const std::array<InstrumentNavNoise, 6>& noise,
                                Eigen::MatrixXd& M,
                                const Eigen::MatrixXd& Cc, const Eigen::MatrixXd& P_start, const std::optional<Eigen::Matrix3d>& attitude_map,
                                NavigationResult& out) {
  const std::vector<TrajectorySample>& S = o.trajectory->samples;
  const BudgetRequest& req = o.budget;
  const Earth& earth = req.earth;
  // The states that can be non-zero.
  std::vector<int> active;
  for (int i = 0; i < kCount; ++i) {
    const bool vertical = i == kVelocity + 2 || i == kPosition + 2;
    if (vertical && o.vertical == VerticalChannel::kNone) continue;
    if (i == kBaro && o.vertical != VerticalChannel::kDamped) continue;
    if (i >= kMarkov && i < kMarkov + 6 && noise[std::size_t(i - kMarkov)].markov_sigma <= 0.0) continue;
    if (i >= kRandomWalk && i < kRandomWalk + 6 && noise[std::size_t(i - kRandomWalk)].random_walk <= 0.0) continue;
    active.push_back(i);
  }
  const int na = int(active.size());
  auto reduce = [&](const Eigen::MatrixXd& X) {
    Eigen::MatrixXd r(na, na);
    for (int a = 0; a < na; ++a)
      for (int b = 0; b < na; ++b) r(a, b) = X(active[std::size_t(a)], active[std::size_t(b)]);
    return r;
  };
  Eigen::MatrixXd Ma(na, M.cols()), P_init = reduce(P_start), P_proc = Eigen::MatrixXd::Zero(na, na);
  for (int a = 0; a < na; ++a) Ma.row(a) = M.row(active[std::size_t(a)]);
  auto full_covariance = [&]() {
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(kCount, kCount);
    const Eigen::MatrixXd Pa = Ma * Cc * Ma.transpose() + P_init + P_proc;
    for (int a = 0; a < na; ++a)
      for (int b = 0; b < na; ++b) P(active[std::size_t(a)], active[std::size_t(b)]) = Pa(a, b);
    return P;
  };
  int row_f = -1;
  for (int a = 0; a < na; ++a)
    if (active[std::size_t(a)] == kSpecificForce) row_f = a;  // kSpecificForce .. kRate + 2 are always active, in order

  auto velocity = [&](std::size_t k) {  // over interval [k, k + 1]
    const TrajectorySample &a = S[k], &b = S[k + 1];
    const double dt = b.t_s - a.t_s, L = 0.5 * (a.latitude_rad + b.latitude_rad), h = 0.5 * (a.height_m + b.height_m);
    const EarthRadii R = wgs84_radii(L);
    return Vec3((b.latitude_rad - a.latitude_rad) * (R.north_m + h) / dt,
                std::remainder(b.longitude_rad - a.longitude_rad, 2.0 * unit::kPi) * (R.east_m + h) * std::cos(L) / dt,
                -(b.height_m - a.height_m) / dt);
  };
  const double dt_out = o.output_interval_s;
  double next_out = dt_out;
  out.points.push_back(point_at(0.0, full_covariance(), attitude_map));
  for (std::size_t k = 0; k + 1 < S.size(); ++k) {
    const TrajectorySample &a = S[k], &b = S[k + 1];
    const double dt = b.t_s - a.t_s;
    KinematicState st;
    st.latitude_rad = 0.5 * (a.latitude_rad + b.latitude_rad);
    st.height_m = 0.5 * (a.height_m + b.height_m);
    st.velocity_ned = velocity(k);
    // The acceleration at the interval's middle by central differences of the intervals' velocities
    // (the vehicle at rest at t = 0 before the first; one-sided at the end).
    auto mid = [&](std::size_t j) { return 0.5 * (S[j].t_s + S[j + 1].t_s); };
    const bool has_next = k + 2 < S.size();
    const Vec3 v_prev = k > 0 ? velocity(k - 1) : Vec3::Zero(), v_next = has_next ? velocity(k + 1) : st.velocity_ned;
    const double t_prev = k > 0 ? mid(k - 1) : S[0].t_s, t_next = has_next ? mid(k + 1) : mid(k);
    const Vec3 accel = (v_next - v_prev) / (t_next - t_prev);
    const EarthRadii R = wgs84_radii(st.latitude_rad);
    const double W = earth.earth_rate_rad_s, L = st.latitude_rad;
    const Vec3 w_ie(W * std::cos(L), 0.0, -W * std::sin(L));
    const Vec3& v = st.velocity_ned;
    const Vec3 w_en(v.y() / (R.east_m + st.height_m), -v.x() / (R.north_m + st.height_m), -v.y() * std::tan(L) / (R.east_m + st.height_m));
    const double g = earth.gravity_m_s2 * (1.0 - 2.0 * st.height_m / R.mean_m());
    st.specific_force_ned = accel + (2.0 * w_ie + w_en).cross(v) - Vec3(0.0, 0.0, g);
    // The body's rate: its turn relative to the navigation frame over the interval, and that frame's.
    const Eigen::AngleAxisd turn(a.C_ned_from_body.transpose() * b.C_ned_from_body);
    const Vec3 w_nb = turn.angle() * turn.axis() / dt;
    const Mat3 C = a.C_ned_from_body * Eigen::AngleAxisd(0.5 * turn.angle(), turn.axis()).toRotationMatrix();
    const Vec3 w_ib = w_nb + C.transpose() * (w_ie + w_en);
    const SensorErrorSensitivity sens = sensor_error_sensitivity(req.spec, C.transpose() * st.specific_force_ned, w_ib);
    const RestErrorModel model = error_model(earth, st, C, req.spec.mounting, noise, o.vertical, o.vertical_time_constant_s);
    const DiscreteStep step = van_loan_step(reduce(model.F), reduce(model.Qc), dt);
    Ma.middleRows(row_f, 3).setZero();
    Ma.middleRows(row_f + 3, 3).setZero();
    Ma.block(row_f, 0, 3, kCoefficientCount) = sens.force_per_coefficient;
    Ma.block(row_f + 3, 0, 3, kCoefficientCount) = sens.rate_per_coefficient;
    Ma = step.Phi * Ma;
    P_init = step.Phi * P_init * step.Phi.transpose();
    P_proc = step.Phi * P_proc * step.Phi.transpose() + step.Qd;
    const bool end = k + 2 == S.size();
    if (b.t_s >= next_out * (1.0 - 1e-12) || end) {
      out.points.push_back(point_at(b.t_s, full_covariance(), attitude_map));
      while (next_out <= b.t_s * (1.0 + 1e-12)) next_out += dt_out;
    }
  }
  out.drift_rate_m_s = out.points.back().horizontal_m / o.duration_s;
  // Contributors to var N + var E at the end.
  int rn = -1;
  for (int a = 0; a < na; ++a)
    if (active[std::size_t(a)] == kPosition) rn = a;
  const Eigen::MatrixXd g = Ma.middleRows(rn, 2);
  out.final_position_per_input = g;
  const Eigen::MatrixXd gC = g * Cc;
  for (int i = 0; i < int(g.cols()); ++i) {
    const double v = gC.col(i).dot(g.col(i));
    if (v != 0.0) out.contributors.push_back({std::string(inputs.calibration[std::size_t(i)].name), v, 0.0});
  }
  const double init = P_init(rn, rn) + P_init(rn + 1, rn + 1), proc = P_proc(rn, rn) + P_proc(rn + 1, rn + 1);
  if (init != 0.0) out.contributors.push_back({"initial (the alignment's noise, the Markov biases' start)", init, 0.0});
  if (proc != 0.0) out.contributors.push_back({"navigation noise (every source)", proc, 0.0});
  const double total = out.points.back().position_m.head<2>().squaredNorm();
  for (auto& c : out.contributors) c.share = total > 0.0 ? c.variance_m2 / total : 0.0;
  std::stable_sort(out.contributors.begin(), out.contributors.end(),
                   [](const NavigationContributor& x, const NavigationContributor& y) { return std::abs(x.variance_m2) > std::abs(y.variance_m2); });
}

}  // namespace

const char* vertical_channel_name(VerticalChannel v) {
  switch (v) {
    case VerticalChannel::kFree: return "free";
    case VerticalChannel::kNone: return "none";
    case VerticalChannel::kDamped: return "damped";
  }
  return "?";
}

VerticalChannel parse_vertical_channel(const std::string& text, const std::string& field) {
  return parse_enum<VerticalChannel>(text, field, {VerticalChannel::kFree, VerticalChannel::kNone, VerticalChannel::kDamped},
                                          vertical_channel_name);
}

const char* initial_attitude_name(InitialAttitude i) {
  switch (i) {
    case InitialAttitude::kAligned: return "aligned";
    case InitialAttitude::kPerfect: return "perfect";
    case InitialAttitude::kIndependent: return "independent";
  }
  return "?";
}

InitialAttitude parse_initial_attitude(const std::string& text, const std::string& field) {
  return parse_enum<InitialAttitude>(text, field, {InitialAttitude::kAligned, InitialAttitude::kPerfect, InitialAttitude::kIndependent},
                                          initial_attitude_name);
}

bool NavigateOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& field, const std::string& what) {
    if (why) *why = "NavigateOptions." + field + ": " + what;
    return false;
  };
  std::string inner;
  if (!budget.IsValid(&inner)) return fail("budget", inner);
  if (const std::string d = rotation_defect(orientation.T_earth_from_body); !d.empty()) return fail("orientation", d);
  auto time_in = [&](const char* field, double v, double hi) -> bool {
    if (!std::isfinite(v) || v < kMinTimeS || v > hi)
      return fail(field, format_number(v) + " s; allowed: " + format_number(kMinTimeS) + " s to " + format_number(hi) + " s");
    return true;
  };
  if (!time_in("duration_s", duration_s, kMaxDurationS)) return false;
  if (!time_in("output_interval_s", output_interval_s, duration_s)) return false;
  if (duration_s / output_interval_s > 1e6)
    return fail("output_interval_s", format_number(output_interval_s) + " s gives more than 1e6 output points over " +
                                         format_number(duration_s) + " s; allowed: at least duration / 1e6");
  if (!time_in("step_s", step_s, output_interval_s)) return false;
  if (output_interval_s / step_s > 1e5)
    return fail("step_s", format_number(step_s) + " s is more than 1e5 steps an output interval; allowed: at least output_interval_s / 1e5");
  if (vertical == VerticalChannel::kDamped && !time_in("vertical_time_constant_s", vertical_time_constant_s, 1e6)) return false;
  if (trajectory) {
    const auto& S = trajectory->samples;
    if (S.size() < 2) return fail("trajectory", std::to_string(S.size()) + " samples; allowed: two or more");
    if (S.size() > 1000000) return fail("trajectory", std::to_string(S.size()) + " samples; allowed: up to 1e6");
    for (std::size_t i = 0; i < S.size(); ++i) {
      const TrajectorySample& x = S[i];
      const std::string at = "trajectory.samples[" + std::to_string(i) + "]";
      if (!(std::isfinite(x.t_s) && std::isfinite(x.latitude_rad) && std::isfinite(x.longitude_rad) && std::isfinite(x.height_m)))
        return fail(at, "a time, latitude, longitude or height that is not finite; allowed: finite numbers");
      if (i == 0 ? x.t_s != 0.0 : !(x.t_s > S[i - 1].t_s)) return fail(at + ".t_s", format_number(x.t_s) + " s; allowed: 0 first, then increasing");
      if (std::abs(x.latitude_rad) > 89.0 * unit::kDeg || std::abs(x.height_m) > 1e5)
        return fail(at, "latitude " + format_number(x.latitude_rad / unit::kDeg) + " deg, height " + format_number(x.height_m) +
                            " m; allowed: |latitude| <= 89 deg, |height| <= 100 km");
      if (const std::string d = rotation_defect(x.C_ned_from_body); !d.empty()) return fail(at + ".C_ned_from_body", d);
    }
  }
  return true;
}

double circular_error_probable(const Eigen::Matrix2d& P) {
  Eigen::Matrix2d S = 0.5 * (P + P.transpose());
  const double tr = S.trace(), det = S.determinant();
  const double disc = std::sqrt(std::max(tr * tr / 4.0 - det, 0.0));
  const double l1 = std::max(tr / 2.0 + disc, 0.0), l2 = std::max(tr / 2.0 - disc, 0.0);
  if (l1 <= 0.0) return 0.0;
  // In the ellipse's whitened coordinates (x = s1 rho cos a, y = s2 rho sin a) the density of rho is
  // rho exp(-rho^2 / 2) at every angle, and |x| <= r is rho <= r / s(a), s(a)^2 = l1 cos^2 a + l2 sin^2 a:
  //   P(r) = 1/pi integral_0^pi (1 - exp(-r^2 / (2 s(a)^2))) da.
  // The integrand is smooth and periodic at any axis ratio (a line too: s = 0 gives 1), so the midpoint
  // rule converges geometrically: 128 points are exact to rounding for these probabilities at any axis
  // ratio (64 leave 2e-8 of the line's value: tests/test_navigation.cc).
  constexpr int n = 128;
  std::array<double, n> inv_s2{};
  for (int i = 0; i < n; ++i) {
    const double a = unit::kPi * (i + 0.5) / n, c = std::cos(a), s = std::sin(a);
    const double s2 = l1 * c * c + l2 * s * s;
    inv_s2[std::size_t(i)] = s2 > 0.0 ? 1.0 / s2 : std::numeric_limits<double>::infinity();
  }
  auto probability = [&](double r, double* slope) {
    double p = 0.0, dp = 0.0;
    for (double w : inv_s2) {
      if (std::isinf(w)) {
        p += 1.0;
        continue;
      }
      p += -std::expm1(-0.5 * r * r * w);
      dp += r * w * std::exp(-0.5 * r * r * w);
    }
    *slope = dp / n;
    return p / n;
  };
  // Newton's method kept inside a bracket [lo, hi] that holds the root (bisection where it would leave).
  double lo = 0.0, hi = 3.0 * std::sqrt(l1), r = 1.1774100225154747 * std::sqrt(0.5 * (l1 + l2));
  for (int it = 0; it < 200; ++it) {
    double slope = 0.0;
    const double f = probability(r, &slope) - 0.5;
    (f < 0.0 ? lo : hi) = r;
    double next = slope > 0.0 ? r - f / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - r) <= 1e-14 * r || hi - lo <= 1e-14 * hi) return next;
    r = next;
  }
  return r;
}

double schuler_period_s(const Earth& earth) {
  return 2.0 * unit::kPi * std::sqrt(wgs84_radii(earth.latitude_rad).mean_m() / earth.gravity_m_s2);
}

NavigationResult run_navigation(const NavigateOptions& given) {
  NavigateOptions options = given;
  if (options.trajectory) {
    const Trajectory& tr = *options.trajectory;
    if (tr.samples.size() < 2) throw InputError("NavigateOptions.trajectory", "fewer than two samples; allowed: two or more");
    const TrajectorySample& s0 = tr.samples.front();
    if (tr.recorded) {
      options.orientation = orientation_from_matrix(ned_from_uen().transpose() * s0.C_ned_from_body, "trajectory start",
                                                    "NavigateOptions.trajectory");
      options.budget.earth.latitude_rad = s0.latitude_rad;
    } else if ((s0.C_ned_from_body - ned_from_uen() * options.orientation.T_earth_from_body).cwiseAbs().maxCoeff() > 1e-9 ||
               std::abs(s0.latitude_rad - options.budget.earth.latitude_rad) > 1e-12) {
      throw InputError("NavigateOptions.trajectory", "starts elsewhere than the alignment (another attitude or latitude); allowed: a "
                                                     "trajectory that starts at the orientation and latitude of the alignment");
    }
    options.duration_s = tr.samples.back().t_s;
    options.output_interval_s = std::min(options.output_interval_s, options.duration_s);
    options.step_s = std::min(options.step_s, options.output_interval_s);
  }
  std::string why;
  if (!options.IsValid(&why)) throw InputError("", why);
  NavigationResult out;
  out.options = options;
  const BudgetRequest& req = options.budget;
  const Mat3& T = options.orientation.T_earth_from_body;
  const Mat3 C = ned_from_uen() * T;  // body to north-east-down
  out.alignment = run_budget_case(req, options.orientation, options.method);
  const AlignmentErrorInputs inputs = alignment_error_inputs(req, out.alignment);
  const ComponentSensitivity comp = component_sensitivity(req.spec, T, req.earth);

  bool flicker = false;
  const auto noise = instrument_noise(req.spec, options.duration_s, &flicker);
  const RestErrorModel model = rest_error_model(req.earth, C, req.spec.mounting, noise, options.vertical, options.vertical_time_constant_s);

  // The states as linear functions of the calibration inputs: the initial attitude (the alignment's
  // sensitivities) and the constant sensor errors (the component sensitivities, as in the budget).
  const int n_in = int(inputs.calibration.size());
  const Eigen::Matrix3d psi_from_e = psi_ned_from_skew_elements();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(kCount, n_in);
  for (int i = 0; i < n_in; ++i) A.block<3, 1>(kAttitude, i) = psi_from_e * skew_elements(inputs.calibration[std::size_t(i)]);
  A.block(kSpecificForce, 0, 3, kCoefficientCount) = req.earth.gravity_m_s2 * comp.J_x_dcoef.topRows<3>();
  A.block(kRate, 0, 3, kCoefficientCount) = req.earth.earth_rate_rad_s * comp.J_x_dcoef.bottomRows<3>();
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();  // the alignment's noise and quantization part
  for (const auto& p : inputs.time_parts) {
    const Eigen::Vector3d col = psi_from_e * skew_elements(p);
    N += p.size * p.size * col * col.transpose();
  }
  const Eigen::MatrixXd& Cc = inputs.calibration_covariance;
  Eigen::MatrixXd A_sensor = A;  // the inputs through the sensor errors only
  A_sensor.middleRows(kAttitude, 3).setZero();
  const Eigen::MatrixXd& A_joint = options.initial == InitialAttitude::kAligned ? A : A_sensor;
  Eigen::MatrixXd P = A_joint * Cc * A_joint.transpose();
  Eigen::Matrix3d attitude0 = Eigen::Matrix3d::Zero();  // the initial attitude's covariance, when independent
  if (options.initial == InitialAttitude::kAligned) P.block<3, 3>(kAttitude, kAttitude) += N;
  if (options.initial == InitialAttitude::kIndependent) {
    const Eigen::MatrixXd full = A.middleRows(kAttitude, 3) * Cc * A.middleRows(kAttitude, 3).transpose() + N;
    attitude0 = full.diagonal().asDiagonal();
    P.block<3, 3>(kAttitude, kAttitude) = attitude0;
  }
  for (int k = 0; k < 6; ++k) P(kMarkov + k, kMarkov + k) = std::pow(noise[std::size_t(k)].markov_sigma, 2);
  if (options.vertical == VerticalChannel::kNone)
    for (int s : {kVelocity + 2, kPosition + 2, kBaro}) {
      P.row(s).setZero();
      P.col(s).setZero();
    }

  const std::optional<Eigen::Matrix3d> budget_map = attitude_error_map(T);
  std::optional<Eigen::Matrix3d> attitude_map;
  if (budget_map) attitude_map = Eigen::Matrix3d(*budget_map * psi_from_e.inverse());
  if (options.trajectory) {
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(kCount, n_in);  // the states per calibration input
    if (options.initial == InitialAttitude::kAligned) M.middleRows(kAttitude, 3) = A.middleRows(kAttitude, 3);
    Eigen::MatrixXd P_start = P - A_joint * Cc * A_joint.transpose();  // the initial noise, Markov and independent parts
    propagate_along_trajectory(options, inputs, noise, M, Cc, P_start, attitude_map, out);
    out.notes.push_back("along the trajectory " + excerpt(options.trajectory->source) + " (" +
                        std::to_string(options.trajectory->samples.size()) + " samples): the dynamics constant over each interval "
                        "between samples; the navigation noise is one contributor, the initial part (the alignment's noise, the "
                        "Markov biases' start) another");
    add_common_notes(options, flicker, out);
    return out;
  }

  // Output times 0, dt, 2 dt, ..., and the end; each interval's transition and noise once (the
  // dynamics are constant at rest).
  const double dt = options.output_interval_s;
  const long full = long(std::floor(options.duration_s / dt * (1.0 + 1e-12)));
  const double rest = options.duration_s - double(full) * dt;
  const DiscreteStep step = interval_step(model, dt, options.step_s);
  std::optional<DiscreteStep> last;
  if (rest > 1e-9 * dt) last = interval_step(model, rest, options.step_s);
  Eigen::MatrixXd Phi_total = Eigen::MatrixXd::Identity(kCount, kCount);
  out.points.push_back(point_at(0.0, P, attitude_map));
  // Per noise source, its accumulated covariance (for the contributors): white, Markov, random walk of
  // each instrument.
  struct Source {
    std::string name;
    Eigen::MatrixXd Qc, X;
    DiscreteStep step, last;
  };
  std::vector<Source> sources;
  for (int k = 0; k < 6; ++k) {
    const InstrumentNavNoise& q = noise[std::size_t(k)];
    const std::array<std::pair<const char*, double>, 3> kinds{{{"random_walk", q.white}, {"bias_instability", q.markov_sigma},
                                                                {"rate_random_walk", q.random_walk}}};
    for (const auto& [kind, level] : kinds) {
      if (level <= 0.0) continue;
      InstrumentNavNoise only{};
      const std::string which = kind;
      if (which == "random_walk") only.white = q.white;
      if (which == "bias_instability") {
        only.markov_sigma = q.markov_sigma;
        only.markov_tau_s = q.markov_tau_s;
      }
      if (which == "rate_random_walk") only.random_walk = q.random_walk;
      std::array<InstrumentNavNoise, 6> one{};
      one[std::size_t(k)] = only;
      Source s;
      s.name = instrument_name(k) + ".noise." + kind;
      s.Qc = rest_error_model(req.earth, C, req.spec.mounting, one, options.vertical, options.vertical_time_constant_s).Qc;
      s.X = Eigen::MatrixXd::Zero(kCount, kCount);
      if (which == "bias_instability") s.X(kMarkov + k, kMarkov + k) = q.markov_sigma * q.markov_sigma;
      RestErrorModel m = model;
      m.Qc = s.Qc;
      s.step = interval_step(m, dt, options.step_s);
      if (last) s.last = interval_step(m, rest, options.step_s);
      sources.push_back(std::move(s));
    }
  }
  auto advance = [&](const DiscreteStep& st) {
    P = st.Phi * P * st.Phi.transpose() + st.Qd;
    Phi_total = st.Phi * Phi_total;
  };
  for (long j = 1; j <= full; ++j) {
    advance(step);
    out.points.push_back(point_at(double(j) * dt, P, attitude_map));
  }
  if (last) {
    advance(*last);
    out.points.push_back(point_at(options.duration_s, P, attitude_map));
  }
  // Each noise source's covariance at the end (its Markov state's initial variance included).
  for (auto& s : sources) {
    const DiscreteStep all = repeated(s.step, full);
    s.X = all.Phi * s.X * all.Phi.transpose() + all.Qd;
    if (last) s.X = s.last.Phi * s.X * s.last.Phi.transpose() + s.last.Qd;
  }
  out.drift_rate_m_s = out.points.back().horizontal_m / options.duration_s;

  // Contributors to var(N) + var(E) at the end.
  const Eigen::MatrixXd G = Phi_total.middleRows(kPosition, 2);
  const double total = P(kPosition, kPosition) + P(kPosition + 1, kPosition + 1);
  auto add = [&](std::string name, double v) {
    if (v != 0.0) out.contributors.push_back({std::move(name), v, 0.0});
  };
  {
    const Eigen::MatrixXd g = G * A_joint;  // 2 x n_in
    out.final_position_per_input = g;
    const Eigen::MatrixXd g_start = G.middleCols(kAttitude, 3) * A_joint.middleRows(kAttitude, 3);
    out.final_position_uncancelled = g_start.cwiseAbs() + (g - g_start).cwiseAbs();
    const Eigen::MatrixXd gC = g * Cc;
    for (int i = 0; i < n_in; ++i) add(std::string(inputs.calibration[std::size_t(i)].name), gC.col(i).dot(g.col(i)));
  }
  const Eigen::MatrixXd G_att = G.middleCols(kAttitude, 3);
  if (options.initial == InitialAttitude::kAligned)
    for (const auto& p : inputs.time_parts) {
      const Eigen::Vector2d col = G_att * (psi_from_e * skew_elements(p));
      add("alignment." + std::string(p.name), p.size * p.size * col.squaredNorm());
    }
  if (options.initial == InitialAttitude::kIndependent) {
    const char* axes[3] = {"north", "east", "down"};
    for (int i = 0; i < 3; ++i) add(std::string("initial_attitude.") + axes[i], attitude0(i, i) * G_att.col(i).squaredNorm());
  }
  for (const auto& s : sources) add(s.name, s.X(kPosition, kPosition) + s.X(kPosition + 1, kPosition + 1));
  for (auto& c : out.contributors) c.share = total > 0.0 ? c.variance_m2 / total : 0.0;
  std::stable_sort(out.contributors.begin(), out.contributors.end(),
                   [](const NavigationContributor& a, const NavigationContributor& b) { return std::abs(a.variance_m2) > std::abs(b.variance_m2); });

  add_common_notes(options, flicker, out);
  return out;
}

}  // namespace isu
