// The table-less calibration's two fits by Ceres, compiled into the solver module (solver/README.md).
#include "solver/ceres_solvers.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <ceres/ceres.h>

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

// Gyros: [g_yz, g_zy, g_xz, g_zx, g_xy, g_yx, k_x, k_y, k_z] with the bias fixed.
template <typename T>
Eigen::Matrix<T, 3, 1> calibrated_rate(const T* p, const Vec3& raw_minus_bias) {
  const T x = p[6] * T(raw_minus_bias[0]), y = p[7] * T(raw_minus_bias[1]), z = p[8] * T(raw_minus_bias[2]);
  return {x - p[0] * y + p[1] * z, p[2] * x + y - p[3] * z, -p[4] * x + p[5] * y + z};
}

// q' = q (x) (0, w) / 2, q = (w, x, y, z) mapping body-at-t vectors into body-at-start ones.
template <typename T>
Eigen::Matrix<T, 4, 1> qdot(const Eigen::Matrix<T, 4, 1>& q, const Eigen::Matrix<T, 3, 1>& w) {
  return T(0.5) * Eigen::Matrix<T, 4, 1>(-q[1] * w[0] - q[2] * w[1] - q[3] * w[2], q[0] * w[0] + q[2] * w[2] - q[3] * w[1],
                                         q[0] * w[1] - q[1] * w[2] + q[3] * w[0], q[0] * w[2] + q[1] * w[1] - q[2] * w[0]);
}

// The rotation over samples [b, e] by RK4 on the linear interpolation of the calibrated rate.
// From sample b to sample e, forwards (b < e) or backwards in time (b > e, negative steps).
template <typename T>
Eigen::Matrix<T, 3, 3> integrate_rotation(const T* p, const ImuLog& log, std::size_t b, std::size_t e, const Vec3& bias) {
  Eigen::Matrix<T, 4, 1> q(T(1), T(0), T(0), T(0));
  Eigen::Matrix<T, 3, 1> w0 = calibrated_rate(p, Vec3(log.gyro.row(Eigen::Index(b)).transpose() - bias));
  const std::ptrdiff_t step = e >= b ? 1 : -1;
  for (std::size_t i = b; i != e; i = std::size_t(std::ptrdiff_t(i) + step)) {
    const std::size_t next = std::size_t(std::ptrdiff_t(i) + step);
    const Eigen::Matrix<T, 3, 1> w1 = calibrated_rate(p, Vec3(log.gyro.row(Eigen::Index(next)).transpose() - bias));
    const Eigen::Matrix<T, 3, 1> wm = T(0.5) * (w0 + w1);
    const T h = T(log.t_s[next] - log.t_s[i]);
    const auto k1 = qdot(q, w0);
    const auto k2 = qdot<T>(q + T(0.5) * h * k1, wm);
    const auto k3 = qdot<T>(q + T(0.5) * h * k2, wm);
    const auto k4 = qdot<T>(q + h * k3, w1);
    q += h / T(6) * (k1 + T(2) * k2 + T(2) * k3 + k4);
    q /= q.norm();
    w0 = w1;
  }
  const T w = q[0], x = q[1], y = q[2], z = q[3];
  Eigen::Matrix<T, 3, 3> R;
  R << T(1) - T(2) * (y * y + z * z), T(2) * (x * y - w * z), T(2) * (x * z + w * y),  //
      T(2) * (x * y + w * z), T(1) - T(2) * (x * x + z * z), T(2) * (y * z - w * x),   //
      T(2) * (x * z - w * y), T(2) * (y * z + w * x), T(1) - T(2) * (x * x + y * y);
  return R;
}

struct GravityDirection {
  const ImuLog* log;
  std::size_t b, e;  // the motion: from the last sample of one interval to the first of the next
  Vec3 bias, u_before, u_after;
  template <typename T>
  bool operator()(const T* p, T* r) const {
    const Eigen::Matrix<T, 3, 3> R = integrate_rotation(p, *log, b, e, bias);
    const Eigen::Matrix<T, 3, 1> pred = R.transpose() * u_before.cast<T>();
    for (int k = 0; k < 3; ++k) r[k] = T(u_after[k]) - pred[k];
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

// A solve's covariance, scaled by the residual variance s^2 = SSR / (n - p).
void finish(ceres::Problem& problem, double* params, int p, int n, double final_cost, TriadCalibration& t, const char* what) {
  if (n <= p)
    throw GeometryError(std::string("the ") + what + " calibration has " + std::to_string(n) + " residuals for " + std::to_string(p) +
                        " parameters; allowed: more static intervals (turn the unit to more positions)");
  t.residual_scale = std::sqrt(2.0 * final_cost / double(n - p));
  t.residual_rms = std::sqrt(2.0 * final_cost / double(n));
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks = {{params, params}};
  if (!cov.Compute(blocks, &problem))
    throw GeometryError(std::string("the ") + what + " parameters are not all observable from these intervals; allowed: more, and more varied, positions");
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(p, p);
  cov.GetCovarianceBlock(params, params, c.data());
  t.covariance = c * (t.residual_scale * t.residual_scale);
  t.estimate = Eigen::Map<Eigen::VectorXd>(params, p);
  t.one_sigma = t.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
}

ceres::Solver::Options solver_options(int max_iterations) {
  ceres::Solver::Options so;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-16;
  so.parameter_tolerance = 1e-14;
  so.logging_type = ceres::SILENT;
  return so;
}

struct AccelFit {
  std::array<double, 9> p{};
  std::array<double, 9> guess{};
  double cost = 0.0;
  int iterations = 0;
};

AccelFit fit_accelerometers(const std::vector<StaticInterval>& iv, double g, int max_iterations) {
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
  f.p = f.guess;
  ceres::Problem problem;
  for (const auto& v : iv)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<GravityMagnitude, 1, 9>(new GravityMagnitude{v.accel_mean, g}), nullptr,
                             f.p.data());
  const ceres::Solver::Options so = solver_options(max_iterations);
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  f.cost = sum.final_cost;
  f.iterations = int(sum.iterations.size());
  return f;
}

}  // namespace

namespace solver {

TablelessResult calibrate_without_table(const ImuLog& log, const TablelessOptions& o) {
  TablelessResult res;
  const double g = o.gravity_m_s2;
  constexpr std::size_t kAccelParams = 9;

  // The threshold: as given, or the candidate multiple whose intervals fit gravity best.
  std::vector<double> multiples = o.detection.threshold_multiple ? std::vector<double>{*o.detection.threshold_multiple} : o.candidate_multiples;
  double best = std::numeric_limits<double>::infinity();
  std::string last_count = "no";
  std::optional<InputError> last_error;
  for (double k : multiples) {
    StaticDetection d;
    try {
      d = detect_static_intervals(log, o.detection, k);
    } catch (const InputError& e) {
      // A multiple too small to find even the initial rest still: the next may.
      if (o.detection.threshold_multiple) throw;
      last_error = e;
      continue;
    }
    last_count = std::to_string(d.intervals.size());
    if (d.intervals.size() <= kAccelParams) continue;
    const AccelFit f = fit_accelerometers(d.intervals, g, o.max_iterations);
    const double rms = accel_rms(f.p.data(), d.intervals, g);
    if (rms < best) {
      best = rms;
      res.detection = std::move(d);
    }
  }
  if (!std::isfinite(best) && last_count == "no" && last_error) throw *last_error;
  if (!std::isfinite(best))
    throw GeometryError("found " + last_count + " static intervals; allowed: at least 10 for the 9 accelerometer parameters (turn the unit to "
                        "more positions, or set the threshold multiple or the minimum interval)");
  return solver::calibrate_from_intervals(log, std::move(res.detection), o);
}

TablelessResult calibrate_from_intervals(const ImuLog& log, StaticDetection detection, const TablelessOptions& o) {
  TablelessResult res;
  res.detection = std::move(detection);
  const double g = o.gravity_m_s2;
  const auto& iv = res.detection.intervals;
  if (iv.size() < 10)
    throw GeometryError(std::to_string(iv.size()) + " static intervals; allowed: at least 10 for the 9 accelerometer parameters");
  const auto rest_it = std::min_element(iv.begin(), iv.end(), [](const StaticInterval& a, const StaticInterval& b) { return a.begin < b.begin; });
  if (rest_it->begin > res.detection.window_samples)
    throw InputError("initial static interval", "not among the intervals; allowed: intervals that include the log's initial rest");

  // Accelerometers.
  AccelFit af = fit_accelerometers(iv, g, o.max_iterations);
  {
    ceres::Problem problem;
    for (const auto& v : iv)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<GravityMagnitude, 1, 9>(new GravityMagnitude{v.accel_mean, g}), nullptr,
                               af.p.data());
    finish(problem, af.p.data(), 9, int(iv.size()), af.cost, res.accel, "accelerometer");
  }
  res.accel.iterations = af.iterations;
  const double* pa = af.p.data();
  res.accel.names = {"a_yz", "a_zy", "a_zx", "s_x", "s_y", "s_z", "b_x", "b_y", "b_z"};
  const std::string araw = log.accel_counts ? log.accel_unit : std::string("m/s^2");
  res.accel.units = {"rad", "rad", "rad", "m/s^2 per " + araw, "m/s^2 per " + araw, "m/s^2 per " + araw, araw, araw, araw};
  res.accel.bias = Vec3(pa[6], pa[7], pa[8]);
  Eigen::Matrix3d Ta;
  Ta << 1, -pa[0], pa[1], 0, 1, -pa[2], 0, 0, 1;
  res.accel.matrix = Ta * Vec3(pa[3], pa[4], pa[5]).asDiagonal();
  res.accel.bias_unit = araw;
  res.accel.matrix_unit = "m/s^2 per " + araw;
  res.accel.frame = "B1 along the calibrated accelerometer x axis, B2 in the plane of its x and y axes (Tedaldi's body frame)";

  // Residuals and noise per interval.
  double before = 0.0, after = 0.0, noise = 0.0;
  for (std::size_t k = 0; k < iv.size(); ++k) {
    IntervalResidual r;
    r.interval = k;
    r.gravity_before_m_s2 = calibrated_accel(af.guess.data(), iv[k].accel_mean).norm() - g;
    r.gravity_after_m_s2 = calibrated_accel(pa, iv[k].accel_mean).norm() - g;
    const Vec3 u = calibrated_accel(pa, iv[k].accel_mean).normalized();
    const Vec3 su = Vec3(pa[3] * u[0], pa[4] * u[1], pa[5] * u[2]);
    const double per_sample = std::sqrt(su.cwiseProduct(su).dot(iv[k].accel_variance));
    r.noise_m_s2 = per_sample / std::sqrt(double(iv[k].samples()));
    noise += per_sample * per_sample;
    before += r.gravity_before_m_s2 * r.gravity_before_m_s2;
    after += r.gravity_after_m_s2 * r.gravity_after_m_s2;
    res.residuals.push_back(r);
  }
  res.gravity_rms_before = std::sqrt(before / double(iv.size()));
  res.gravity_rms_after = std::sqrt(after / double(iv.size()));
  res.sample_noise_m_s2 = std::sqrt(noise / double(iv.size()));

  // Gyros: the bias from the initial rest, then the 9 parameters of T_g K_g.
  const StaticInterval& rest = *rest_it;
  const Vec3 bg = rest.gyro_mean;
  std::vector<GravityDirection> motions;
  for (std::size_t k = 0; k + 1 < iv.size(); ++k) {
    const bool forwards = iv[k + 1].begin > iv[k].begin;
    motions.push_back({&log, forwards ? iv[k].end - 1 : iv[k].begin, forwards ? iv[k + 1].begin : iv[k + 1].end - 1, bg,
                       calibrated_accel(pa, iv[k].accel_mean).normalized(), calibrated_accel(pa, iv[k + 1].accel_mean).normalized()});
  }
  std::array<double, 9> pg{0, 0, 0, 0, 0, 0, 1, 1, 1};
  const auto direction_cost = [&](const std::array<double, 9>& p) {
    double s = 0.0;
    for (const auto& m : motions) {
      double r[3];
      m(p.data(), r);
      s += r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    }
    return s;
  };
  if (log.gyro_counts) {
    // Counts have no scale to start from: the common scale that best turns the gravity directions,
    // on a logarithmic grid from 1e-8 to 1 rad/s per count.
    double best_cost = std::numeric_limits<double>::infinity(), best_scale = 1.0;
    for (int i = 0; i <= 160; ++i) {
      const double s = std::pow(10.0, -8.0 + 8.0 * i / 160.0);
      const std::array<double, 9> p{0, 0, 0, 0, 0, 0, s, s, s};
      const double c = direction_cost(p);
      if (c < best_cost) best_cost = c, best_scale = s;
    }
    pg[6] = pg[7] = pg[8] = best_scale;
  }
  {
    ceres::Problem problem;
    for (const auto& m : motions)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<GravityDirection, 3, 9>(new GravityDirection(m)), nullptr, pg.data());
    const ceres::Solver::Options so = solver_options(o.max_iterations);
    ceres::Solver::Summary sum;
    ceres::Solve(so, &problem, &sum);
    finish(problem, pg.data(), 9, 3 * int(motions.size()), sum.final_cost, res.gyro, "gyro");
    res.gyro.iterations = int(sum.iterations.size());
  }
  const std::string graw = log.gyro_counts ? log.gyro_unit : std::string("rad/s");
  // The gyro's triad adds its bias, with the one-sigma of the initial rest's mean (per-sample scatter
  // over sqrt(samples)), independent of the rest.
  res.gyro.names = {"g_yz", "g_zy", "g_xz", "g_zx", "g_xy", "g_yx", "k_x", "k_y", "k_z", "b_x", "b_y", "b_z"};
  res.gyro.units = {"rad", "rad", "rad", "rad", "rad", "rad", "rad/s per " + graw, "rad/s per " + graw, "rad/s per " + graw, graw, graw, graw};
  Eigen::VectorXd est(12), sig(12);
  est << res.gyro.estimate, bg;
  const Vec3 bias_sigma = (rest.gyro_variance / double(rest.samples())).cwiseSqrt();
  sig << res.gyro.one_sigma, bias_sigma;
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(12, 12);
  cov.topLeftCorner(9, 9) = res.gyro.covariance;
  for (int k = 0; k < 3; ++k) cov(9 + k, 9 + k) = bias_sigma[k] * bias_sigma[k];
  res.gyro.estimate = est;
  res.gyro.one_sigma = sig;
  res.gyro.covariance = cov;
  res.gyro.bias = bg;
  Eigen::Matrix3d Tg;
  Tg << 1, -pg[0], pg[1], pg[2], 1, -pg[3], -pg[4], pg[5], 1;
  res.gyro.matrix = Tg * Vec3(pg[6], pg[7], pg[8]).asDiagonal();
  res.gyro.bias_unit = graw;
  res.gyro.matrix_unit = "rad/s per " + graw;
  res.gyro.frame = res.accel.frame;
  for (std::size_t k = 0; k < motions.size(); ++k) {
    double r[3];
    motions[k](pg.data(), r);
    res.residuals[k + 1].direction_rad = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  }
  if (res.gravity_rms_after > 10.0 * res.sample_noise_m_s2)
    res.warnings.push_back("the gravity-magnitude residual after calibration, " + format_number(res.gravity_rms_after, 3) +
                           " m/s^2, is more than 10 times the per-sample noise of the static intervals (" +
                           format_number(res.sample_noise_m_s2, 3) + " m/s^2): the model may not fit this unit");
  return res;
}

}  // namespace solver
}  // namespace isu
