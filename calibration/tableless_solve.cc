// The table-less calibration's two fits (tableless_calibration.h): Levenberg-Marquardt on the 9
// accelerometer parameters with Jet derivatives, the gyros' on preintegrated rotations
// (gyro_direction_fit.h). No Ceres solver: a table-less calibration does not load the solver module.
#include "calibration/tableless_solve.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <ceres/jet.h>

#include "calibration/gyro_direction_fit.h"
#include "calibration/least_squares_covariance.h"
#include "calibration/log_plausibility.h"
#include "models/input_error.h"
#include "models/units.h"

namespace isu {
namespace {

using Vec3 = Eigen::Vector3d;

// Parameters: accelerometers [a_yz, a_zy, a_zx, s_x, s_y, s_z, b_x, b_y, b_z].
template <typename T>
Eigen::Matrix<T, 3, 1> calibrated_accel(const T* p, const Vec3& raw) {
  const T vx = T(raw[0]) - p[6], vy = T(raw[1]) - p[7], vz = T(raw[2]) - p[8];
  const T sx = p[3] * vx, sy = p[4] * vy, sz = p[5] * vz;
  return {sx - p[0] * sy + p[1] * sz, sy - p[2] * sz, sz};
}

struct GravityMagnitude {
  Vec3 raw;
  double g;
  template <typename T>
  bool operator()(const T* p, T* r) const {
    r[0] = calibrated_accel(p, raw).norm() - T(g);
    return true;
  }
};

double accel_rms(const double* p, const std::vector<StaticInterval>& iv, double g) {
  double s = 0.0;
  for (const auto& v : iv) {
    const double r = calibrated_accel(p, v.accel_mean).norm() - g;
    s += r * r;
  }
  return std::sqrt(s / double(iv.size()));
}

// One residual block's value and Jacobian in its 9 parameters, by forward-mode automatic
// differentiation (Ceres' Jet: header-only, no solver).
template <typename Functor, int N>
Eigen::Matrix<double, N, 9> block_jacobian(const Functor& functor, const double* p, double* value = nullptr) {
  using J9 = ceres::Jet<double, 9>;
  J9 x[9];
  for (int i = 0; i < 9; ++i) x[i] = J9(p[i], i);
  J9 r[N];
  functor(x, r);
  Eigen::Matrix<double, N, 9> J;
  for (int k = 0; k < N; ++k) {
    J.row(k) = r[k].v.transpose();
    if (value) value[k] = r[k].a;
  }
  return J;
}

// A per-sample variance of raw channels, floored at the quantization of one count (1/12 count^2)
// when they are counts: a quiet channel that reads one value throughout is not noiseless.
Vec3 floored_variance(const Vec3& v, bool counts) { return counts ? v.cwiseMax(1.0 / 12.0) : v; }

// Two unit vectors orthogonal to u (the tangent plane of the gravity direction).
Eigen::Matrix<double, 3, 2> tangent_basis(const Vec3& u) {
  const Vec3 helper = std::abs(u[0]) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = u.cross(helper).normalized(), e2 = u.cross(e1);
  Eigen::Matrix<double, 3, 2> E;
  E << e1, e2;
  return E;
}

// The variance of an interval's mean on each channel: the larger of the white-noise value (per-sample
// variance over the samples, floored at a count's quantization) and that of batch means over 0.1 s
// batches (the variance of the batches' means over their number), which holds the hand's tremor and
// whatever else is correlated over less than a batch.
Vec3 mean_variance(const Eigen::Matrix<double, Eigen::Dynamic, 3>& x, const StaticInterval& v, bool counts, double ts) {
  const Vec3 white = floored_variance(v.accel_variance, counts) / double(v.samples());
  const std::size_t len = std::max<std::size_t>(2, std::size_t(std::lround(0.1 / ts)));
  const std::size_t batches = v.samples() / len;
  if (batches < 4) return white;
  Vec3 sum = Vec3::Zero(), sum2 = Vec3::Zero();
  for (std::size_t b = 0; b < batches; ++b) {
    const Vec3 m = x.middleRows(Eigen::Index(v.begin + b * len), Eigen::Index(len)).colwise().mean().transpose();
    const Vec3 d = m - v.accel_mean;
    sum += d;
    sum2 += d.cwiseProduct(d);
  }
  const double B = double(batches);
  const Vec3 var_batch = (sum2 - sum.cwiseProduct(sum) / B) / (B - 1.0);
  return white.cwiseMax(var_batch / B);
}

// The calibrated gravity direction of a raw reading, and its derivative in the 9 accelerometer parameters.
struct GravityUnit {
  Vec3 raw;
  template <typename T>
  bool operator()(const T* p, T* u) const {
    const Eigen::Matrix<T, 3, 1> a = calibrated_accel(p, raw);
    const T n = a.norm();
    for (int k = 0; k < 3; ++k) u[k] = a[k] / n;
    return true;
  }
};
Eigen::Matrix<double, 3, 9> gravity_unit_jacobian(const double* pa, const Vec3& raw) { return block_jacobian<GravityUnit, 3>(GravityUnit{raw}, pa); }

// The accelerometer fit's residuals |a_k| - g and their Jacobian at p.
void gravity_jacobian(const std::vector<StaticInterval>& iv, double g, const double* p, Eigen::MatrixXd& J, Eigen::VectorXd& r) {
  J.resize(Eigen::Index(iv.size()), 9);
  r.resize(Eigen::Index(iv.size()));
  for (std::size_t k = 0; k < iv.size(); ++k) {
    double v = 0.0;
    J.row(Eigen::Index(k)) = block_jacobian<GravityMagnitude, 1>(GravityMagnitude{iv[k].accel_mean, g}, p, &v);
    r[Eigen::Index(k)] = v;
  }
}

// The 26 directions of a cube's faces, edges and corners, with their names in the triad's frame.
std::vector<std::pair<Vec3, std::string>> cube_directions() {
  std::vector<std::pair<Vec3, std::string>> out;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z) {
        if (x == 0 && y == 0 && z == 0) continue;
        std::string name;
        for (const auto& [c, axis] : {std::pair<int, char>{x, 'x'}, {y, 'y'}, {z, 'z'}})
          if (c != 0) name += std::string(c > 0 ? "+" : "-") + axis;
        out.push_back({Vec3(x, y, z).normalized(), name});
      }
  return out;
}

// The physical scales of the weakly-determined rule: 1 rad for an angle, |s| for a scale factor, and
// for a bias in raw units what one g (accelerometers) reads.
Eigen::VectorXd parameter_scales(const std::vector<std::string>& names, const Eigen::VectorXd& est, const double* scale_of_axis,
                                 double full_scale) {
  Eigen::VectorXd s(Eigen::Index(names.size()));
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string& n = names[i];
    const int axis = n.back() - 'x';
    if (n[0] == 'b') s[Eigen::Index(i)] = full_scale > 0.0 ? full_scale / std::abs(scale_of_axis[axis]) : 0.0;
    else if (n[0] == 's' || n[0] == 'k') s[Eigen::Index(i)] = std::abs(est[Eigen::Index(i)]);
    else s[Eigen::Index(i)] = 1.0;
  }
  return s;
}

// --- Holding parameters the log cannot see at the prior (TablelessOptions::prior). ---

double median_of_three(const double* v) { return std::max(std::min(v[0], v[1]), std::min(std::max(v[0], v[1]), v[2])); }

// Parameter `name`'s prior nominal and one-sigma in its own unit (TablelessPrior): `p` the triad's 9
// fitted parameters, whose scale factors start at `scale_at` (accelerometers 3, gyros 6) and biases at 6.
struct PriorValue {
  double value = 0.0, one_sigma = 0.0;
};
PriorValue prior_value(const std::string& name, const double* p, bool accel, bool counts, const TablelessPrior& prior) {
  const int scale_at = accel ? 3 : 6;
  const double scale = counts ? median_of_three(p + scale_at) : 1.0;
  PriorValue v;
  if (name[0] == 'b') {
    const int axis = name.back() - 'x';
    v.value = counts ? median_of_three(p + 6) : 0.0;
    v.one_sigma = prior.accel_bias_m_s2[axis] / std::abs(scale);
  } else if (name[0] == 's' || name[0] == 'k') {
    const int axis = name.back() - 'x';
    v.value = scale;
    v.one_sigma = std::abs(scale) * (accel ? prior.accel_scale_relative : prior.gyro_scale_relative)[axis];
  } else {
    // An angle a_yz, g_xz: the first letter after '_' is the instrument whose axis it tilts.
    const int axis = name[2] - 'x';
    v.one_sigma = (accel ? prior.accel_misalignment_rad : prior.gyro_misalignment_rad)[axis];
  }
  return v;
}

// What one triad's fit holds at the prior, kept across its rounds of fitting.
struct Holding {
  std::array<bool, 9> held{};
  Eigen::VectorXd variance = Eigen::VectorXd::Zero(9);
  std::vector<TriadCalibration::Held> list;
  std::vector<bool> mask() const { return std::vector<bool>(held.begin(), held.end()); }
  // Holds parameter i at its prior in `start` (the next round's start), with why.
  void hold(int i, const std::vector<std::string>& names, std::array<double, 9>& start, bool accel, bool counts, const TablelessPrior& prior,
            double sigma_from_log, const std::string& reason) {
    const PriorValue v = prior_value(names[std::size_t(i)], start.data(), accel, counts, prior);
    start[std::size_t(i)] = v.value;
    held[std::size_t(i)] = true;
    variance[i] = v.one_sigma * v.one_sigma;
    list.push_back({names[std::size_t(i)], reason + "; held at the prior (" + prior.source + "): " + format_number(v.value, 6) + " +- " +
                                              format_number(v.one_sigma, 2),
                    "", v.value, v.one_sigma, sigma_from_log, "", ""});
  }
};

// The next parameter to hold, or -1: with a prior, the first the log cannot see at all, else the weakly
// determined one whose one-sigma exceeds the prior's by the largest factor. `cov` is null when the
// free parameters are not all determined (then `undetermined` names them).
struct HoldChoice {
  int index = -1;
  double sigma_from_log = 0.0;
  std::string reason;
};
HoldChoice next_to_hold(const std::vector<int>& undetermined, const LeastSquaresCovariance* cov, const Eigen::VectorXd& scales,
                        const std::vector<std::string>& names, const double* p, bool accel, bool counts, const TablelessOptions& o) {
  HoldChoice c;
  if (!o.prior) return c;
  if (!undetermined.empty()) {
    c.index = undetermined.front();
    c.sigma_from_log = std::numeric_limits<double>::infinity();
    c.reason = "the log cannot see it (a zero direction of the information)";
    return c;
  }
  double worst = 1.0;
  for (const WeakParameter& w : weakly_determined(*cov, scales, o.weak_fraction, o.weak_ratio)) {
    const PriorValue v = prior_value(names[std::size_t(w.index)], p, accel, counts, *o.prior);
    const double ratio = v.one_sigma > 0.0 ? w.one_sigma / v.one_sigma : std::numeric_limits<double>::infinity();
    if (ratio > worst) {
      worst = ratio;
      c.index = w.index;
      c.sigma_from_log = w.one_sigma;
      c.reason = "the log determines it to one-sigma " + format_number(w.one_sigma, 2) + ", " +
                 (std::isfinite(ratio) ? format_number(ratio, 3) + " times" : std::string("more than")) + " the prior's";
    }
  }
  return c;
}

// One round of a triad's fit (accelerometers or gyros), with what is held so far: the covariance when
// nothing more is to be held, or nullopt after holding the next parameter at the prior in `start`,
// the next round's start. Without a prior, a parameter the log cannot see is refused here.
// `full_scale`: what one g reads, for the accelerometer biases' physical scale (0 for the gyros).
struct TriadRound {
  const std::vector<std::string>& names;
  const char* what;  // "accelerometer", "gyro"
  bool accel, counts;
  double full_scale;
};
std::optional<LeastSquaresCovariance> covariance_or_hold(const TriadRound& t, const Eigen::MatrixXd& J, const Eigen::VectorXd& r,
                                                         const Eigen::MatrixXd& Sigma, const std::array<double, 9>& p,
                                                         const TablelessOptions& o, Holding& holding, std::array<double, 9>& start) {
  const std::vector<int> unseen = undetermined_parameters(J, holding.mask());
  std::optional<LeastSquaresCovariance> cov;
  if (unseen.empty() || !o.prior) cov = least_squares_covariance_holding(J, r, Sigma, o.sigma_from, t.names, t.what, holding.mask(), holding.variance);
  const Eigen::VectorXd est = Eigen::Map<const Eigen::VectorXd>(p.data(), 9);
  const HoldChoice next = next_to_hold(unseen, cov ? &*cov : nullptr, parameter_scales(t.names, est, p.data() + (t.accel ? 3 : 6), t.full_scale),
                                       t.names, p.data(), t.accel, t.counts, o);
  if (next.index < 0) return cov;
  start = p;
  holding.hold(next.index, t.names, start, t.accel, t.counts, *o.prior, next.sigma_from_log, next.reason);
  return std::nullopt;
}

// The triad's covariance fields from a least-squares covariance.
void take_covariance(const LeastSquaresCovariance& c, TriadCalibration& t) {
  t.covariance = c.used;
  t.one_sigma = c.used.diagonal().cwiseMax(0.0).cwiseSqrt();
  t.one_sigma_prior = c.prior.diagonal().cwiseMax(0.0).cwiseSqrt();
  t.one_sigma_fit = c.fit.diagonal().cwiseMax(0.0).cwiseSqrt();
  t.residual_scale = std::sqrt(c.fit_variance);
  t.residual_rms = std::sqrt(c.ssr / double(c.residuals));
  t.fit_to_prior = c.fit_to_prior;
  t.degrees_of_freedom = c.residuals - c.parameters;
  t.can_judge_itself = c.can_judge_itself;
  t.sigma_rule = c.used_rule;
}

struct AccelFit {
  std::array<double, 9> p{};
  std::array<double, 9> guess{};
  int iterations = 0;
};

// The fit from the guess of each axis's range, or from `start` with the parameters `held` fixed there.
AccelFit fit_accelerometers(const std::vector<StaticInterval>& iv, double g, int max_iterations, const std::array<double, 9>* start = nullptr,
                            const std::array<bool, 9>& held = {}) {
  AccelFit f;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& v : iv) {
    lo = lo.cwiseMin(v.accel_mean);
    hi = hi.cwiseMax(v.accel_mean);
  }
  for (int k = 0; k < 3; ++k) {
    const double half = 0.5 * (hi[k] - lo[k]);
    if (!(half > 0.0))
      throw GeometryError("accelerometer " + std::string(1, char('x' + k)) +
                          " reads the same in every static interval: the unit was not turned; allowed: positions that point each axis up and down");
    f.guess[std::size_t(3 + k)] = g / half;  // each axis saw about +g and -g
    f.guess[std::size_t(6 + k)] = 0.5 * (hi[k] + lo[k]);
  }
  f.p = start ? *start : f.guess;
  // Levenberg-Marquardt on the 9 parameters (the normal equations are 9 x 9), to a relative change
  // of the cost of 1e-14 or a scaled step of 1e-14.
  using Vec9 = Eigen::Matrix<double, 9, 1>;
  using Mat9 = Eigen::Matrix<double, 9, 9>;
  Eigen::MatrixXd J;
  Eigen::VectorXd r;
  gravity_jacobian(iv, g, f.p.data(), J, r);
  double cost = 0.5 * r.squaredNorm(), lambda = 1e-4;
  for (int it = 0; it < max_iterations; ++it) {
    ++f.iterations;
    const Mat9 JtJ = J.transpose() * J;
    Vec9 Jtr = J.transpose() * r;
    Mat9 A = JtJ;
    A.diagonal() += lambda * JtJ.diagonal().cwiseMax(1e-300);
    hold_in_normal_equations(A, Jtr, held);
    const Vec9 step = -A.ldlt().solve(Jtr);
    std::array<double, 9> trial = f.p;
    for (int i = 0; i < 9; ++i) trial[std::size_t(i)] += step[i];
    Eigen::MatrixXd Jt;
    Eigen::VectorXd rt;
    gravity_jacobian(iv, g, trial.data(), Jt, rt);
    const double trial_cost = 0.5 * rt.squaredNorm();
    if (trial_cost < cost) {
      const double gain = cost - trial_cost;
      const double scaled_step = (step.cwiseProduct(JtJ.diagonal().cwiseSqrt())).norm();
      f.p = trial;
      J = std::move(Jt);
      r = std::move(rt);
      cost = trial_cost;
      lambda = std::max(1e-12, lambda / 10.0);
      if (gain <= 1e-14 * cost || scaled_step <= 1e-14 * std::sqrt(2.0 * cost + 1e-300)) break;
    } else {
      lambda *= 10.0;
      if (lambda > 1e14) break;
    }
  }
  return f;
}

}  // namespace

namespace tableless {

TablelessResult calibrate_without_table(const ImuLog& log, const TablelessOptions& o) {
  const double g = o.gravity_m_s2;
  constexpr std::size_t kAccelParams = 9;
  // The detection: as given, or searched over windows and threshold multiples (Tedaldi IV-A searches
  // the multiple); the initial rest and the shortest interval from the data unless given.
  const std::vector<double> windows = o.automatic_window ? o.candidate_windows_s : std::vector<double>{o.detection.window_s};
  const std::vector<double> multiples =
      o.detection.threshold_multiple ? std::vector<double>{*o.detection.threshold_multiple} : o.candidate_multiples;
  std::string rest_note;
  double initial_rest = o.detection.initial_static_s;
  if (o.automatic_initial_rest) {
    initial_rest = find_initial_rest_s(log, 1.0);
    rest_note = "initial rest: the first " + format_number(initial_rest, 3) + " s (found: where the accelerometers' moving variance first " +
                "exceeds 10 times its level at the start)";
  }
  struct Candidate {
    StaticDetection d;
    double window = 0.0, fit_variance = 0.0;
    std::size_t dof = 0;
  };
  std::optional<Candidate> best;
  std::size_t most = 0, tried = 0;
  const double sample_time = log.sample_time_s();
  std::optional<InputError> last_error;
  for (const double w : windows) {
    StaticOptions so = o.detection;
    so.window_s = w;
    if (o.automatic_initial_rest) so.initial_static_s = std::max(initial_rest, w);
    if (o.automatic_min_interval) so.min_interval_s = w;
    if (!so.IsValid(nullptr)) continue;
    const std::vector<double> variance_norm = moving_variance_norm(log.accel, static_window_samples(sample_time, w));
    for (const double k : multiples) {
      StaticDetection d;
      try {
        d = detect_static_intervals(log, so, k, sample_time, variance_norm);
      } catch (const InputError& e) {
        // A multiple too small to find even the initial rest still: the next may.
        if (windows.size() == 1 && multiples.size() == 1) throw;
        last_error = e;
        continue;
      }
      ++tried;
      most = std::max(most, d.intervals.size());
      if (d.intervals.size() <= kAccelParams) continue;
      const AccelFit f = fit_accelerometers(d.intervals, g, o.max_iterations);
      const double rms = accel_rms(f.p.data(), d.intervals, g);
      Candidate c{std::move(d), w, 0.0, 0};
      c.dof = c.d.intervals.size() - kAccelParams;
      c.fit_variance = rms * rms * double(c.d.intervals.size()) / double(c.dof);
      // At least 5 degrees of freedom beat fewer (a fit with one cannot judge itself); then the least scatter.
      const auto rank = [](const Candidate& x) { return std::min<std::size_t>(x.dof, 5); };
      if (!best || rank(c) > rank(*best) || (rank(c) == rank(*best) && c.fit_variance < best->fit_variance)) best = std::move(c);
    }
  }
  if (!best && tried == 0 && last_error) throw *last_error;
  if (!best)
    throw GeometryError("found at most " + std::to_string(most) + " static intervals; allowed: at least 10 for the 9 accelerometer parameters (turn the " +
                        "unit to more positions, or set --static-window, --static-threshold or --min-interval)");
  StaticDetection chosen = std::move(best->d);
  std::vector<std::string> notes;
  if (!rest_note.empty()) notes.push_back(rest_note);
  if (windows.size() * multiples.size() > 1)
    notes.push_back("detector: window " + format_number(best->window, 3) + " s, threshold " + format_number(chosen.multiple, 3) +
                    " x the initial rest's moving variance, shortest interval " +
                    format_number(o.automatic_min_interval ? best->window : o.detection.min_interval_s, 3) + " s: " +
                    std::to_string(chosen.intervals.size()) + " intervals, the least scatter of the accelerometer fit (" +
                    format_number(std::sqrt(best->fit_variance), 3) + " m/s^2) among the " + std::to_string(tried) + " detections tried" +
                    (best->dof >= 5 ? " that leave it at least 5 degrees of freedom" : ""));
  TablelessResult res = tableless::calibrate_from_intervals(log, std::move(chosen), o);
  res.detection_window_s = best->window;
  res.detection_initial_rest_s = o.automatic_initial_rest ? std::max(initial_rest, best->window) : o.detection.initial_static_s;
  res.detection_min_interval_s = o.automatic_min_interval ? best->window : o.detection.min_interval_s;
  res.notes.insert(res.notes.begin(), notes.begin(), notes.end());
  return res;
}

}  // namespace tableless

namespace {

// --- The steps of calibrate_from_intervals, in order. ---

// The index of the initial rest among the intervals (the gyro bias comes from it); refuses fewer than
// 10 intervals and intervals that leave the rest out.
std::size_t initial_rest_index(const StaticDetection& d) {
  const auto& iv = d.intervals;
  if (iv.size() < 10)
    throw GeometryError(std::to_string(iv.size()) + " static intervals; allowed: at least 10 for the 9 accelerometer parameters");
  const auto rest_it = std::min_element(iv.begin(), iv.end(), [](const StaticInterval& a, const StaticInterval& b) { return a.begin < b.begin; });
  if (rest_it->begin > d.window_samples)
    throw InputError("initial static interval", "not among the intervals; allowed: intervals that include the log's initial rest");
  return std::size_t(rest_it - iv.begin());
}

// The accelerometer triad: its fit, and what the gyro step needs of it (each interval's gravity
// direction, the noise of its mean and of its |a| - g).
struct AccelStep {
  AccelFit fit;
  Eigen::Matrix3d M;
  std::vector<Vec3> units, mean_var;  // per interval: calibrated gravity direction; variance of the raw mean
  Eigen::VectorXd noise_var;          // per interval: the variance of its |a| - g
  LeastSquaresCovariance cov;
};
AccelStep calibrate_accelerometer_triad(const ImuLog& log, const std::vector<StaticInterval>& iv, const TablelessOptions& o,
                                        TablelessResult& res) {
  const double g = o.gravity_m_s2;
  AccelStep a;
  a.fit = fit_accelerometers(iv, g, o.max_iterations);
  res.accel.names = {"a_yz", "a_zy", "a_zx", "s_x", "s_y", "s_z", "b_x", "b_y", "b_z"};
  const std::string araw = log.accel_counts ? log.accel_unit : std::string("m/s^2");
  res.accel.units = {"rad", "rad", "rad", "m/s^2 per " + araw, "m/s^2 per " + araw, "m/s^2 per " + araw, araw, araw, araw};
  const std::size_t m_iv = iv.size();
  const double sample_time = log.sample_time_s();
  // The noise of each interval's mean on each channel, from its own scatter (the fit does not change it).
  a.mean_var.resize(m_iv);
  for (std::size_t k = 0; k < m_iv; ++k) a.mean_var[k] = mean_variance(log.accel, iv[k], log.accel_counts, sample_time);
  Holding holding;
  const TriadRound round{res.accel.names, "accelerometer", true, log.accel_counts, g};
  // Each round fits with what is held so far; with a prior, a parameter the log cannot see (or sees
  // worse than the prior) is held and the rest fitted again.
  for (;;) {
    const double* pa = a.fit.p.data();
    a.M = accel_triad_matrix(pa);
    // Each interval's |a| - g has the noise of its mean: u^T M Sigma_mean M^T u.
    a.noise_var = Eigen::VectorXd::Zero(Eigen::Index(m_iv));
    a.units.resize(m_iv);
    for (std::size_t k = 0; k < m_iv; ++k) {
      a.units[k] = calibrated_accel(pa, iv[k].accel_mean).normalized();
      const Vec3 mu = a.M.transpose() * a.units[k];
      a.noise_var[Eigen::Index(k)] = mu.cwiseProduct(mu).dot(a.mean_var[k]);
    }
    Eigen::MatrixXd J;
    Eigen::VectorXd r;
    gravity_jacobian(iv, g, pa, J, r);
    std::array<double, 9> start;
    if (auto cov = covariance_or_hold(round, J, r, Eigen::MatrixXd(a.noise_var.asDiagonal()), a.fit.p, o, holding, start)) {
      a.cov = std::move(*cov);
      break;
    }
    a.fit = fit_accelerometers(iv, g, o.max_iterations, &start, holding.held);
  }
  res.accel.held_at_prior = holding.list;
  const double* pa = a.fit.p.data();
  take_covariance(a.cov, res.accel);
  res.accel.estimate = Eigen::Map<const Eigen::VectorXd>(pa, 9);
  res.accel.iterations = a.fit.iterations;
  res.accel.bias = Vec3(pa[6], pa[7], pa[8]);
  res.accel.matrix = a.M;
  res.accel.bias_unit = araw;
  res.accel.matrix_unit = "m/s^2 per " + araw;
  res.accel.frame = "B1 along the calibrated accelerometer x axis, B2 in the plane of its x and y axes (Tedaldi's body frame)";

  // Residuals and noise per interval.
  double before = 0.0, after = 0.0, noise = 0.0;
  for (std::size_t k = 0; k < m_iv; ++k) {
    IntervalResidual r;
    r.interval = k;
    r.gravity_before_m_s2 = calibrated_accel(a.fit.guess.data(), iv[k].accel_mean).norm() - g;
    r.gravity_after_m_s2 = calibrated_accel(pa, iv[k].accel_mean).norm() - g;
    r.noise_m_s2 = std::sqrt(a.noise_var[Eigen::Index(k)]);
    noise += a.noise_var[Eigen::Index(k)] * double(iv[k].samples());
    before += r.gravity_before_m_s2 * r.gravity_before_m_s2;
    after += r.gravity_after_m_s2 * r.gravity_after_m_s2;
    res.residuals.push_back(r);
  }
  res.gravity_rms_before = std::sqrt(before / double(m_iv));
  res.gravity_rms_after = std::sqrt(after / double(m_iv));
  res.sample_noise_m_s2 = std::sqrt(noise / double(m_iv));
  res.accel.prior_residual_scale = std::sqrt(a.noise_var.mean());
  return a;
}

// The motions between consecutive intervals. Each is integrated from the last sample of one interval
// to the first of the next (Tedaldi): as little static time as may be, since a real gyro's bias moves
// with its orientation (the Xsens log's g-sensitivity: integrated from the intervals' middles its
// residuals grow from 0.008 to 0.022 rad). The intervals are the still windows' centres, not widened
// to the windows' reach, which on a turn's slow start would take in part of the turn and leave it out
// of the integration (scale factors 0.4 % large on simulated hand turns).
struct Motions {
  std::vector<DirectionMotion> motions;
  std::vector<std::pair<std::size_t, std::size_t>> intervals;  // (from, to)
};
Motions motions_between(const std::vector<StaticInterval>& iv, const std::vector<Vec3>& units) {
  Motions m;
  for (std::size_t k = 0; k + 1 < iv.size(); ++k) {
    const bool fwd = iv[k + 1].begin > iv[k].begin;
    m.motions.push_back({fwd ? iv[k].end - 1 : iv[k].begin, fwd ? iv[k + 1].begin : iv[k + 1].end - 1, units[k], units[k + 1]});
    m.intervals.push_back({k, k + 1});
  }
  return m;
}

}  // namespace

namespace tableless {

std::array<double, 9> gyro_fit_start(const ImuLog& log, const std::vector<DirectionMotion>& motions, const Vec3& bg) {
  std::array<double, 9> pg{0, 0, 0, 0, 0, 0, 1, 1, 1};
  if (!log.gyro_counts) return pg;
  // Counts have no scale to start from. A turn about a fixed axis across gravity turns the gravity
  // direction by its whole angle, s |sum of raw increments|: the ratios of the measured angles to the
  // raw ones, at their upper fifth (axes that are not across gravity give less), then the best of a
  // few scales about it.
  std::vector<double> ratios;
  for (const auto& m : motions) {
    Vec3 sum = Vec3::Zero();
    const std::ptrdiff_t step = m.e > m.b ? 1 : -1;
    for (std::size_t i = m.b; i != m.e; i = std::size_t(std::ptrdiff_t(i) + step)) {
      const std::size_t j = std::size_t(std::ptrdiff_t(i) + step);
      sum += (0.5 * (log.gyro.row(Eigen::Index(i)) + log.gyro.row(Eigen::Index(j))).transpose() - bg) * (log.t_s[j] - log.t_s[i]);
    }
    const double alpha = std::acos(std::max(-1.0, std::min(1.0, m.u_before.dot(m.u_after))));
    if (alpha > 0.2 && sum.norm() > 0.0) ratios.push_back(alpha / sum.norm());
  }
  double s0 = 1.0;
  if (!ratios.empty()) {
    std::sort(ratios.begin(), ratios.end());
    s0 = ratios[std::min(ratios.size() - 1, std::size_t(0.8 * double(ratios.size())))];
  }
  double best_cost = std::numeric_limits<double>::infinity(), best_scale = s0;
  for (const double f : {0.5, 0.7, 0.85, 1.0, 1.15, 1.4, 2.0}) {
    const std::array<double, 9> p{0, 0, 0, 0, 0, 0, s0 * f, s0 * f, s0 * f};
    const double c = direction_ssr(log, motions, bg, p);
    if (c < best_cost) best_cost = c, best_scale = s0 * f;
  }
  pg[6] = pg[7] = pg[8] = best_scale;
  return pg;
}

double end_jitter_variance(const ImuLog& log, const StaticInterval& v, bool at_end, const Eigen::Matrix3d& Mg, const Vec3& bg,
                           const Eigen::Matrix3d& Q_rate, double ts) {
  const std::size_t len = std::min<std::size_t>(v.samples(), std::max<std::size_t>(5, std::size_t(std::lround(1.0 / ts))));
  const std::size_t b0 = at_end ? v.end - len : v.begin;
  std::vector<Vec3> theta(len);
  Vec3 acc = Vec3::Zero();
  for (std::size_t i = 0; i < len; ++i) {
    acc += Mg * (log.gyro.row(Eigen::Index(b0 + i)).transpose() - bg) * ts;
    theta[i] = acc;
  }
  // Remove the best straight line per axis.
  const double nlen = double(len), tm = 0.5 * (nlen - 1.0);
  Vec3 mean = Vec3::Zero(), slope = Vec3::Zero();
  double stt = 0.0;
  for (std::size_t i = 0; i < len; ++i) mean += theta[i] / nlen;
  for (std::size_t i = 0; i < len; ++i) {
    slope += (double(i) - tm) * (theta[i] - mean);
    stt += (double(i) - tm) * (double(i) - tm);
  }
  slope /= std::max(stt, 1e-300);
  double v2 = 0.0;
  for (std::size_t i = 0; i < len; ++i) v2 += (theta[i] - mean - slope * (double(i) - tm)).squaredNorm();
  v2 /= 3.0 * nlen;  // per axis
  const double white = Q_rate.trace() / 3.0 * ts * (nlen * ts) / 15.0;
  return std::max(0.0, v2 - white);
}

}  // namespace tableless

namespace {

// The prior noise of the gyro fit's residuals, on the tangent components of each motion's residual
// (2 per motion: the residual of two unit vectors has no radial part to first order), with the
// Jacobians of those residuals in the gyro triad's 9 parameters (Jg), the accelerometers' (G_a) and
// the gyro bias (G_b), and the bias's own covariance.
struct GyroResidualNoise {
  Eigen::MatrixXd Jg, G_a, G_b, Sigma;
  Eigen::VectorXd r;
  Eigen::Matrix3d Sigma_b;
};
GyroResidualNoise gyro_residual_noise(const ImuLog& log, const std::vector<StaticInterval>& iv, std::size_t rest_index, const AccelStep& a,
                                      const Motions& mv, const GyroDirectionFit& gfit, const Eigen::Matrix3d& Mg, const Vec3& bg,
                                      const Eigen::MatrixXd& accel_covariance) {
  const std::size_t m_iv = iv.size(), nm = mv.motions.size();
  const double* pa = a.fit.p.data();
  const StaticInterval& rest = iv[rest_index];
  const Eigen::Index n2 = Eigen::Index(2 * nm);
  GyroResidualNoise out;
  out.Jg.resize(n2, 9);
  out.G_a.resize(n2, 9);
  out.G_b.resize(n2, 3);
  out.r.resize(n2);
  out.Sigma = Eigen::MatrixXd::Zero(n2, n2);
  const double ts = log.sample_time_s();
  const Vec3 rest_var = floored_variance(rest.gyro_variance, log.gyro_counts);
  const Eigen::Matrix3d Q_rate = Mg * rest_var.asDiagonal() * Mg.transpose();  // per-sample rate covariance, (rad/s)^2
  // The earth rate: the rest's mean holds it in the rest's orientation, each other position another
  // (orientations unknown: each position's earth rate a random vector of Omega^2/3 per axis). The
  // rest's part is common to every motion, as a bias error is (it joins the bias's covariance); each
  // other position's enters the two motions that meet in it, for the time spent in it.
  const double earth_rate = 7.292115e-5;  // rad/s
  const double earth_var = earth_rate * earth_rate / 3.0;
  // Per interval: the noise of its mean gravity direction, (I - u u^T) M Sigma_mean M^T (I - u u^T) / |a|^2.
  std::vector<Eigen::Matrix3d> Sigma_u(m_iv);
  std::vector<Eigen::Matrix<double, 3, 9>> du_dpa(m_iv);
  for (std::size_t k = 0; k < m_iv; ++k) {
    const Vec3 acc = calibrated_accel(pa, iv[k].accel_mean);
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - a.units[k] * a.units[k].transpose();
    Sigma_u[k] = P * a.M * a.mean_var[k].asDiagonal() * a.M.transpose() * P / acc.squaredNorm();
    du_dpa[k] = gravity_unit_jacobian(pa, iv[k].accel_mean);
  }
  // The hand's jitter at each end of each interval (tableless::end_jitter_variance).
  std::vector<double> jitter_begin(m_iv), jitter_end(m_iv);
  for (std::size_t k = 0; k < m_iv; ++k) {
    jitter_begin[k] = tableless::end_jitter_variance(log, iv[k], false, Mg, bg, Q_rate, ts);
    jitter_end[k] = tableless::end_jitter_variance(log, iv[k], true, Mg, bg, Q_rate, ts);
  }
  for (std::size_t k = 0; k < nm; ++k) {
    const auto [i, j] = mv.intervals[k];
    const DirectionMotion& mo = mv.motions[k];
    const PreintegratedRotation& rot = gfit.rotations[k];
    const Vec3 pred = rot.R.transpose() * a.units[i];
    const Eigen::Matrix<double, 3, 2> E = tangent_basis(a.units[j]);
    const Eigen::Index row = Eigen::Index(2 * k);
    out.Jg.middleRows(row, 2) = E.transpose() * direction_jacobian(mo, rot);
    out.r.segment(row, 2) = E.transpose() * direction_residual(mo, rot);
    // The accelerometers' parameters move both gravity directions (r = u_j - R^T u_i).
    out.G_a.middleRows(row, 2) = E.transpose() * (du_dpa[j] - rot.R.transpose() * du_dpa[i]);
    out.G_b.middleRows(row, 2) = E.transpose() * direction_bias_jacobian(mo, rot);
    // Noise of this motion alone: its white rate noise and the jitter at its two ends.
    const double T = std::abs(log.t_s[mo.e] - log.t_s[mo.b]);
    const Eigen::Matrix3d Sp = skew3(pred), Su = skew3(a.units[j]);
    const Eigen::Matrix3d Sphi = Q_rate * ts * T;
    const bool fwd = mo.e > mo.b;
    const double jit_from = fwd ? jitter_end[i] : jitter_begin[i], jit_to = fwd ? jitter_begin[j] : jitter_end[j];
    out.Sigma.block(row, row, 2, 2) +=
        E.transpose() * (Sp * (Sphi + jit_from * Eigen::Matrix3d::Identity()) * Sp.transpose() + jit_to * Su * Su.transpose()) * E;
  }
  const Vec3 bias_sigma = (rest_var / double(rest.samples())).cwiseSqrt();
  // The interval means' direction noise, shared by the two motions at each interval.
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n2, Eigen::Index(3 * m_iv));
  for (std::size_t k = 0; k < nm; ++k) {
    const auto [i, j] = mv.intervals[k];
    const Eigen::Matrix3d& R = gfit.rotations[k].R;
    const Eigen::Matrix<double, 3, 2> E = tangent_basis(a.units[j]);
    B.block(Eigen::Index(2 * k), Eigen::Index(3 * j), 2, 3) += E.transpose();
    B.block(Eigen::Index(2 * k), Eigen::Index(3 * i), 2, 3) -= E.transpose() * R.transpose();
  }
  // The earth rate of each position but the rest, over the part of each motion spent in it: from the
  // middle of the interval to halfway through the turn that leaves it, and from halfway through the
  // arriving turn to the middle of the next.
  Eigen::MatrixXd G_e = Eigen::MatrixXd::Zero(n2, Eigen::Index(3 * m_iv));
  for (std::size_t k = 0; k < nm; ++k) {
    const auto [i, j] = mv.intervals[k];
    const DirectionMotion& mo = mv.motions[k];
    const Vec3 pred = gfit.rotations[k].R.transpose() * a.units[i];
    const Eigen::Matrix<double, 3, 2> E = tangent_basis(a.units[j]);
    const double t_from = log.t_s[mo.b], t_to = log.t_s[mo.e];
    const bool fwd = mo.e > mo.b;
    const double edge_from = fwd ? iv[i].t_end_s : iv[i].t_begin_s, edge_to = fwd ? iv[j].t_begin_s : iv[j].t_end_s;
    const double turn_middle = 0.5 * (edge_from + edge_to);
    const double in_from = std::abs(turn_middle - t_from), in_to = std::abs(t_to - turn_middle);
    const Eigen::Matrix<double, 2, 3> Pk = -E.transpose() * skew3(pred);
    if (i != rest_index) G_e.block(Eigen::Index(2 * k), Eigen::Index(3 * i), 2, 3) += Pk * in_from;
    if (j != rest_index) G_e.block(Eigen::Index(2 * k), Eigen::Index(3 * j), 2, 3) += Pk * in_to;
  }
  Eigen::MatrixXd Sigma_means = Eigen::MatrixXd::Zero(Eigen::Index(3 * m_iv), Eigen::Index(3 * m_iv));
  for (std::size_t k = 0; k < m_iv; ++k) Sigma_means.block(Eigen::Index(3 * k), Eigen::Index(3 * k), 3, 3) = Sigma_u[k];
  // The bias: the rest mean's noise, and the earth rate it holds (Omega^2/3 per axis, in raw units).
  const Eigen::Matrix3d Mgi = Mg.inverse();
  out.Sigma_b = Eigen::Matrix3d(bias_sigma.cwiseAbs2().asDiagonal()) + earth_var * Mgi * Mgi.transpose();
  out.Sigma += B * Sigma_means * B.transpose() + out.G_a * accel_covariance * out.G_a.transpose() +
               out.G_b * out.Sigma_b * out.G_b.transpose() + earth_var * G_e * G_e.transpose();
  return out;
}

// The gyro triad's 12 x 12 result: the 9 fitted parameters with the bias (the initial rest's mean:
// per-sample scatter over sqrt(samples)), which the fit used; the covariance holds their correlation,
// and the triad's with the accelerometers' parameters (the gravity directions).
void assemble_gyro_triad(const ImuLog& log, const std::array<double, 9>& pg, const Vec3& bg, const std::vector<std::string>& gyro_names,
                         const LeastSquaresCovariance& gyro_cov, const GyroResidualNoise& noise, SigmaFrom sigma_from, TablelessResult& res) {
  const std::string graw = log.gyro_counts ? log.gyro_unit : std::string("rad/s");
  res.gyro.names = gyro_names;
  res.gyro.names.insert(res.gyro.names.end(), {"b_x", "b_y", "b_z"});
  res.gyro.units = {"rad", "rad", "rad", "rad", "rad", "rad", "rad/s per " + graw, "rad/s per " + graw, "rad/s per " + graw, graw, graw, graw};
  Eigen::VectorXd est(12);
  est << Eigen::Map<const Eigen::VectorXd>(pg.data(), 9), bg;
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(12, 12);
  cov.topLeftCorner(9, 9) = res.gyro.covariance;
  // Cross terms of the prior: dp = -A dr, dr holding G_b db and G_a dp_a. (Widened covariances keep
  // them: adding a positive multiple of the 9 x 9 block keeps the whole positive semi-definite.)
  const double cross_scale = sigma_from == SigmaFrom::kFit ? std::sqrt(std::min(1.0, gyro_cov.fit_to_prior)) : 1.0;
  const Eigen::MatrixXd cov_pb = -cross_scale * gyro_cov.response * noise.G_b * noise.Sigma_b;
  cov.topRightCorner(9, 3) = cov_pb;
  cov.bottomLeftCorner(3, 9) = cov_pb.transpose();
  cov.bottomRightCorner(3, 3) = noise.Sigma_b;
  res.gyro_accel_covariance = Eigen::MatrixXd::Zero(12, 9);
  res.gyro_accel_covariance.topRows(9) = -cross_scale * gyro_cov.response * noise.G_a * res.accel.covariance;
  res.gyro.estimate = est;
  res.gyro.covariance = cov;
  res.gyro.one_sigma = cov.diagonal().cwiseMax(0.0).cwiseSqrt();
  for (Eigen::VectorXd* v : {&res.gyro.one_sigma_prior, &res.gyro.one_sigma_fit}) {
    Eigen::VectorXd w(12);
    w << *v, noise.Sigma_b.diagonal().cwiseSqrt();
    *v = w;
  }
  res.gyro.bias = bg;
  res.gyro.matrix = gyro_triad_matrix(pg.data());
  res.gyro.bias_unit = graw;
  res.gyro.matrix_unit = "rad/s per " + graw;
  res.gyro.frame = res.accel.frame;
}

// The parameters the remedy is sought for: the weakly determined, then those held at the prior.
std::vector<int> remedy_targets(const std::vector<WeakParameter>& weak, const TriadCalibration& t) {
  std::vector<int> targets;
  for (const auto& w : weak) targets.push_back(w.index);
  for (const auto& h : t.held_at_prior)
    targets.push_back(int(std::find(t.names.begin(), t.names.end(), h.name) - t.names.begin()));
  return targets;
}

// The held parameters' remedy: the observation `best` found for all targets (remedy_targets; the held
// come after the `weak` first), with each one-sigma before and after.
void held_remedies(std::size_t weak, const BestObservation& best, const std::string& what, TriadCalibration& t) {
  for (std::size_t k = 0; k < t.held_at_prior.size(); ++k) {
    TriadCalibration::Held& h = t.held_at_prior[k];
    h.remedy = what + " (one-sigma " + format_number(h.one_sigma, 2) + " -> " + format_number(best.one_sigma_after[Eigen::Index(weak + k)], 2) + ")";
  }
}

// The accelerometer parameters the log leaves weakly determined, each with the position (gravity
// along a cube direction of the accelerometer frame) that would determine it best.
void weak_accelerometer_parameters(const AccelStep& a, double g, const TablelessOptions& o, TablelessResult& res) {
  const double* pa = a.fit.p.data();
  const Eigen::VectorXd scales = parameter_scales(res.accel.names, res.accel.estimate, pa + 3, g);
  const auto weak = weakly_determined(a.cov, scales, o.weak_fraction, o.weak_ratio);
  if (weak.empty() && res.accel.held_at_prior.empty()) return;
  const auto dirs = cube_directions();
  std::vector<Eigen::MatrixXd> rows;
  const Eigen::Matrix3d Mi = a.M.inverse();
  for (const auto& [d, name] : dirs) {
    const GravityMagnitude gm{Mi * (g * d) + res.accel.bias, g};
    rows.push_back(block_jacobian<GravityMagnitude, 1>(gm, pa));
  }
  const std::vector<int> targets = remedy_targets(weak, res.accel);
  std::vector<double> sorted(a.noise_var.data(), a.noise_var.data() + a.noise_var.size());
  std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2), sorted.end());
  const BestObservation best = best_added_observation(res.accel.covariance, rows, sorted[sorted.size() / 2], targets);
  for (std::size_t t = 0; t < weak.size(); ++t) {
    TriadCalibration::Weak w{res.accel.names[std::size_t(weak[t].index)], weak[t].reason, "", weak[t].one_sigma, "", ""};
    if (best.index >= 0)
      w.remedy = "a position with gravity along " + dirs[std::size_t(best.index)].second + " of the accelerometer frame (one-sigma " +
                 format_number(weak[t].one_sigma, 2) + " -> " + format_number(best.one_sigma_after[Eigen::Index(t)], 2) + ")";
    res.accel.weakly_determined.push_back(w);
  }
  if (best.index >= 0) held_remedies(weak.size(), best, "a position with gravity along " + dirs[std::size_t(best.index)].second +
                                                        " of the accelerometer frame", res.accel);
}

// The gyro parameters the log leaves weakly determined, each with the turn (a quarter turn about a
// frame axis from a face-down position not along it) that would determine it best.
void weak_gyro_parameters(const std::array<double, 9>& pg, const Vec3& bg, const std::vector<std::string>& gyro_names,
                          const LeastSquaresCovariance& gyro_cov, const GyroResidualNoise& noise, const TablelessOptions& o,
                          TablelessResult& res) {
  const Eigen::VectorXd scales = parameter_scales(gyro_names, res.gyro.estimate.head(9), pg.data() + 6, 0.0);
  const auto weak = weakly_determined(gyro_cov, scales, o.weak_fraction, o.weak_ratio);
  if (weak.empty() && res.gyro.held_at_prior.empty()) return;
  const Eigen::Matrix3d Mgi = gyro_triad_matrix(pg.data()).inverse();
  ImuLog turn;
  const std::size_t steps = 101;
  turn.t_s.resize(steps);
  turn.gyro.resize(Eigen::Index(steps), 3);
  turn.accel = Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(Eigen::Index(steps), 3);
  std::vector<Eigen::MatrixXd> rows;
  std::vector<std::string> labels;
  const double pi = 3.14159265358979323846;
  std::vector<ImuLog> turns;
  turns.reserve(3);
  for (int axis = 0; axis < 3; ++axis) {
    ImuLog& lg = turns.emplace_back(turn);
    for (std::size_t i = 0; i < steps; ++i) {
      const double t = double(i) / double(steps - 1);  // one second, rate (pi/4)(1 - cos 2 pi t)
      lg.t_s[i] = t;
      const Vec3 w = Vec3::Unit(axis) * (pi / 4.0) * (1.0 - std::cos(2.0 * pi * t));
      lg.gyro.row(Eigen::Index(i)) = (Mgi * w + bg).transpose();
    }
    for (int face = 0; face < 6; ++face) {
      if (face / 2 == axis) continue;
      const Vec3 u0 = Vec3::Unit(face / 2) * (face % 2 ? -1.0 : 1.0);
      const PreintegratedRotation rot = preintegrate_rotation(pg.data(), lg, 0, steps - 1, bg);
      const Vec3 u1 = rot.R.transpose() * u0;
      rows.push_back(tangent_basis(u1).transpose() * direction_jacobian(DirectionMotion{0, steps - 1, u0, u1}, rot));
      labels.push_back(std::string("a quarter turn about ") + char('x' + axis) + " from gravity along " + (face % 2 ? "-" : "+") +
                       char('x' + face / 2));
    }
  }
  const std::vector<int> targets = remedy_targets(weak, res.gyro);
  const BestObservation best = best_added_observation(res.gyro.covariance.topLeftCorner(9, 9), rows, noise.Sigma.diagonal().mean(), targets);
  for (std::size_t t = 0; t < weak.size(); ++t) {
    TriadCalibration::Weak w{gyro_names[std::size_t(weak[t].index)], weak[t].reason, "", weak[t].one_sigma, "", ""};
    if (best.index >= 0)
      w.remedy = labels[std::size_t(best.index)] + " of the accelerometer frame (one-sigma " + format_number(weak[t].one_sigma, 2) + " -> " +
                 format_number(best.one_sigma_after[Eigen::Index(t)], 2) + ")";
    res.gyro.weakly_determined.push_back(w);
  }
  if (best.index >= 0) held_remedies(weak.size(), best, labels[std::size_t(best.index)] + " of the accelerometer frame", res.gyro);
}

// Warnings on what the fits cannot say of themselves, and on a model that does not fit.
void fit_warnings(TablelessResult& res) {
  for (const auto* t : {&res.accel, &res.gyro})
    for (const auto& h : t->held_at_prior)
      res.warnings.push_back(std::string(t == &res.accel ? "accelerometer " : "gyro ") + h.name + ": " + h.reason +
                             " (its one-sigma is the prior's, not the log's)");
  for (const auto* t : {&res.accel, &res.gyro})
    if (!t->can_judge_itself)
      res.warnings.push_back(std::string("the ") + (t == &res.accel ? "accelerometer" : "gyro") + " fit has n - p = " +
                             std::to_string(t->degrees_of_freedom) +
                             " degrees of freedom: it cannot judge its own scatter, and its one-sigmas rest on the intervals' own noise "
                             "(turn the unit to more positions)");
  if (res.gravity_rms_after > 10.0 * res.sample_noise_m_s2)
    res.warnings.push_back("the gravity-magnitude residual after calibration, " + format_number(res.gravity_rms_after, 3) +
                           " m/s^2, is more than 10 times the per-sample noise of the static intervals (" +
                           format_number(res.sample_noise_m_s2, 3) + " m/s^2): the model may not fit this unit");
}

}  // namespace

namespace tableless {

TablelessResult calibrate_from_intervals(const ImuLog& log, StaticDetection detection, const TablelessOptions& o) {
  TablelessResult res;
  res.detection = std::move(detection);
  const auto& iv = res.detection.intervals;
  const std::size_t rest_index = initial_rest_index(res.detection);
  check_triads_not_swapped(res.detection);

  const AccelStep a = calibrate_accelerometer_triad(log, iv, o, res);

  // Gyros: the bias from the initial rest, then the 9 parameters of T_g K_g.
  const Vec3 bg = iv[rest_index].gyro_mean;
  const Motions mv = motions_between(iv, a.units);
  const std::vector<std::string> gyro_names = {"g_yz", "g_zy", "g_xz", "g_zx", "g_xy", "g_yx", "k_x", "k_y", "k_z"};
  std::array<double, 9> start = gyro_fit_start(log, mv.motions, bg);
  Holding holding;
  GyroDirectionFit gfit;
  int iterations = 0, passes = 0;
  std::optional<GyroResidualNoise> noise;
  std::optional<LeastSquaresCovariance> gyro_cov;
  const TriadRound round{gyro_names, "gyro", false, log.gyro_counts, 0.0};
  // As the accelerometers' (calibrate_accelerometer_triad): rounds that hold what the log cannot see.
  while (!gyro_cov) {
    gfit = fit_gyro_directions(log, mv.motions, bg, start, o.max_iterations, holding.held);
    iterations += gfit.iterations;
    passes += gfit.passes;
    noise = gyro_residual_noise(log, iv, rest_index, a, mv, gfit, gyro_triad_matrix(gfit.p.data()), bg, res.accel.covariance);
    gyro_cov = covariance_or_hold(round, noise->Jg, noise->r, noise->Sigma, gfit.p, o, holding, start);
  }
  res.gyro.held_at_prior = holding.list;
  const std::array<double, 9> pg = gfit.p;
  res.gyro.iterations = iterations;
  res.gyro.passes = passes;
  take_covariance(*gyro_cov, res.gyro);
  res.gyro.prior_residual_scale = std::sqrt(noise->Sigma.diagonal().mean());
  assemble_gyro_triad(log, pg, bg, gyro_names, *gyro_cov, *noise, o.sigma_from, res);
  for (std::size_t k = 0; k < mv.motions.size(); ++k) res.residuals[k + 1].direction_rad = direction_residual(mv.motions[k], gfit.rotations[k]).norm();
  res.gyro.residual_rms = std::sqrt(gfit.ssr / double(mv.motions.size()));

  weak_accelerometer_parameters(a, o.gravity_m_s2, o, res);
  weak_gyro_parameters(pg, bg, gyro_names, *gyro_cov, *noise, o, res);
  fit_warnings(res);
  return res;
}

}  // namespace tableless
}  // namespace isu
