#include "navigate/strapdown_monte_carlo.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include <Eigen/Eigenvalues>

#include "budget/sensitivity.h"
#include "models/input_error.h"
#include "models/random_stream.h"
#include "models/units.h"
#include "navigate/rest_error_model.h"

namespace isu {
namespace {

// The rotation exp([θ×]) to second order: the angles of one sample are below 1e-5 rad, where the
// third-order term is below 1e-16 of it.
Mat3 small_rotation(const Vec3& theta) {
  const Mat3 S = cross_matrix(theta);
  return Mat3::Identity() + S + 0.5 * S * S;
}

// What every run shares.
struct Setup {
  NavigateOptions nav;
  BudgetResult alignment;
  Eigen::MatrixXd input_factor;   // L with L L^T = the calibration inputs' covariance
  Eigen::Matrix<double, 3, kCoefficientCount> D_f, D_w;  // constant sensor errors per coefficient (SI)
  int n_inputs = 0;
  Vec3 f_body, w_body;             // the true specific force and rate, body
  std::array<Vec3, 6> axis;        // the instruments' input axes, body
  std::array<double, 6> white{};   // their angle / velocity random walk N
  double alignment_s = 600.0;
  std::vector<double> times_s;
};

struct RunSums {
  std::vector<Eigen::Vector3d> sum_sq;
};

void one_run(const Setup& s, const StrapdownMonteCarloOptions& o, int run, RunSums& out) {
  RandomStream rng(o.seed, std::uint64_t(run));
  const Earth& e = s.nav.budget.earth;
  Eigen::VectorXd z(s.n_inputs);
  for (int i = 0; i < s.n_inputs; ++i) z[i] = rng.normal();
  const Eigen::VectorXd c = s.input_factor * z;
  const Vec3 e_f = s.D_f * c.head(kCoefficientCount), e_w = s.D_w * c.head(kCoefficientCount);

  // One block's white noise, as the body-frame increments it adds (rad, m/s).
  auto block_noise = [&](double block_s, Vec3* dtheta, Vec3* dv) {
    dtheta->setZero();
    dv->setZero();
    for (int k = 0; k < 6; ++k) {
      if (s.white[std::size_t(k)] <= 0.0) continue;
      const Vec3 n = s.white[std::size_t(k)] * std::sqrt(block_s) * rng.normal() * s.axis[std::size_t(k)];
      (k < 3 ? *dtheta : *dv) += n;
    }
  };

  // The alignment's still data, block by block, averaged.
  const double h = 1.0 / o.rate_hz;
  const long align_samples = std::max(1L, long(std::llround(s.alignment_s * o.rate_hz)));
  const long per_block = std::max(1L, long(std::llround(o.noise_block_s * o.rate_hz)));
  Vec3 sum_theta = Vec3::Zero(), sum_v = Vec3::Zero();
  for (long i = 0; i < align_samples; i += per_block) {
    const long n = std::min(per_block, align_samples - i);
    Vec3 nt, nv;
    block_noise(double(n) * h, &nt, &nv);
    sum_theta += nt;
    sum_v += nv;
  }
  const double T_a = double(align_samples) * h;
  const Vec3 g_meas = s.f_body + e_f + sum_v / T_a, w_meas = s.w_body + e_w + sum_theta / T_a;
  const AlignmentGeometry& geo = s.alignment.geometry;
  Eigen::VectorXd x(geo.input_count());
  double dalpha = 0.0;
  if (geo.method == Method::kMirror) {
    x = c.segment(kCoefficientCount, 4);
  } else {
    x << (g_meas - s.f_body) / e.gravity_m_s2, (w_meas - s.w_body) / e.earth_rate_rad_s;
    if (geo.method == Method::kLevel) dalpha = c[kCoefficientCount];
  }
  Mat3 C = ned_from_uen() * computed_alignment(geo, x, dalpha);

  // Navigation at rest, vertical channel left out.
  const EarthRadii R = wgs84_radii(e.latitude_rad);
  const double L0 = e.latitude_rad, sL0 = std::sin(L0), cL0 = std::cos(L0), W = e.earth_rate_rad_s;
  Vec3 v = Vec3::Zero();
  double dL = 0.0, dlon = 0.0;
  const Vec3 gravity(0.0, 0.0, e.gravity_m_s2);
  std::size_t next_out = 0;
  auto record = [&](std::size_t k) {
    out.sum_sq[k] += Eigen::Vector3d(dL * R.north_m, dlon * R.east_m * cL0, 0.0).cwiseAbs2();
  };
  record(next_out++);
  const long total = long(std::llround(s.times_s.back() * o.rate_hz));
  long step = 0;
  while (step < total) {
    const long n = std::min(per_block, total - step);
    Vec3 nt, nv;
    block_noise(double(n) * h, &nt, &nv);
    const Vec3 dtheta = (s.w_body + e_w) * h + nt / double(n), dvel = (s.f_body + e_f) * h + nv / double(n);
    const Mat3 body_turn = small_rotation(dtheta);
    for (long i = 0; i < n; ++i, ++step) {
      // sin and cos of the computed latitude to third order in its change (below 1e-3 rad here).
      const double sL = sL0 * (1.0 - 0.5 * dL * dL) + cL0 * dL, cL = cL0 * (1.0 - 0.5 * dL * dL) - sL0 * dL;
      const Vec3 w_ie(W * cL, 0.0, -W * sL);
      const Vec3 w_en(v.y() / R.east_m, -v.x() / R.north_m, -v.y() * (sL / cL) / R.east_m);
      Vec3 dv_n = C * dvel + (gravity - (2.0 * w_ie + w_en).cross(v)) * h;
      dv_n.z() = 0.0;  // the vertical channel left out
      C = small_rotation(-(w_ie + w_en) * h) * C * body_turn;
      const Vec3 v_mid = v + 0.5 * dv_n;
      v += dv_n;
      dL += v_mid.x() / R.north_m * h;
      dlon += v_mid.y() / (R.east_m * cL) * h;
      while (next_out < s.times_s.size() && double(step + 1) * h >= s.times_s[next_out] * (1.0 - 1e-12)) record(next_out++);
    }
  }
}

}  // namespace

bool StrapdownMonteCarloOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& field, const std::string& what) {
    if (why) *why = "StrapdownMonteCarloOptions." + field + ": " + what;
    return false;
  };
  if (runs < 1 || runs > 100000) return fail("runs", std::to_string(runs) + "; allowed: 1 to 100000");
  if (!std::isfinite(rate_hz) || rate_hz < 1.0 || rate_hz > 1e4) return fail("rate_hz", format_number(rate_hz) + " Hz; allowed: 1 to 10000 Hz");
  if (!std::isfinite(noise_block_s) || noise_block_s * rate_hz < 1.0 - 1e-9)
    return fail("noise_block_s", format_number(noise_block_s) + " s; allowed: one sample (1 / rate_hz) or more");
  if (threads < 0 || threads > 1024) return fail("threads", std::to_string(threads) + "; allowed: 0 (the hardware's) to 1024");
  return true;
}

StrapdownMonteCarloResult run_strapdown_monte_carlo(const NavigateOptions& nav, const StrapdownMonteCarloOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError("", why);
  if (nav.vertical != VerticalChannel::kNone)
    throw InputError("NavigateOptions.vertical", std::string(vertical_channel_name(nav.vertical)) + "; allowed in the Monte Carlo: none");
  if (nav.initial != InitialAttitude::kAligned)
    throw InputError("NavigateOptions.initial", std::string(initial_attitude_name(nav.initial)) + "; allowed in the Monte Carlo: aligned");
  for (int k = 0; k < 6; ++k) {
    const DatasheetNoise& d = nav.budget.spec.noise[std::size_t(k)];
    if (d.bias_instability > 0.0 || d.rate_random_walk > 0.0 || d.quantization > 0.0)
      throw InputError("NavigateOptions.budget.spec.noise", "bias instability, rate random walk or quantization on instrument " +
                                                                std::to_string(k + 1) + "; allowed in the Monte Carlo: white noise only");
  }
  // The output times and the alignment, as run_navigation has them.
  const NavigationResult reference = run_navigation(nav);
  Setup s;
  s.nav = nav;
  s.alignment = reference.alignment;
  for (const auto& p : reference.points) s.times_s.push_back(p.t_s);
  const AlignmentErrorInputs inputs = alignment_error_inputs(nav.budget, s.alignment);
  s.n_inputs = int(inputs.calibration.size());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(inputs.calibration_covariance);
  s.input_factor = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  const Mat3& T = nav.orientation.T_earth_from_body;
  const ComponentSensitivity comp = component_sensitivity(nav.budget.spec, T, nav.budget.earth);
  s.D_f = nav.budget.earth.gravity_m_s2 * comp.J_x_dcoef.topRows<3>();
  s.D_w = nav.budget.earth.earth_rate_rad_s * comp.J_x_dcoef.bottomRows<3>();
  s.f_body = s.alignment.geometry.g_body;
  s.w_body = s.alignment.geometry.w_body;
  for (int k = 0; k < 6; ++k) {
    s.axis[std::size_t(k)] = k < 3 ? nav.budget.spec.mounting.gyro[std::size_t(k)].input : nav.budget.spec.mounting.accel[std::size_t(k - 3)].input;
    s.white[std::size_t(k)] = nav.budget.spec.noise[std::size_t(k)].random_walk;
  }
  if (nav.budget.dt_s) s.alignment_s = *nav.budget.dt_s;

  // Runs in fixed chunks, each summed in run order and the chunks in chunk order: the result does not
  // depend on the threads.
  constexpr int kChunk = 16;
  const int chunks = (o.runs + kChunk - 1) / kChunk;
  std::vector<RunSums> sums(static_cast<std::size_t>(chunks));
  for (auto& r : sums) r.sum_sq.assign(s.times_s.size(), Eigen::Vector3d::Zero());
  int threads = o.threads > 0 ? o.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, chunks);
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      for (int chunk; (chunk = next++) < chunks;)
        for (int run = chunk * kChunk; run < std::min(o.runs, (chunk + 1) * kChunk); ++run) one_run(s, o, run, sums[std::size_t(chunk)]);
    });
  for (auto& th : pool) th.join();

  StrapdownMonteCarloResult out;
  out.runs = o.runs;
  out.times_s = s.times_s;
  for (std::size_t k = 0; k < s.times_s.size(); ++k) {
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    for (const auto& r : sums) total += r.sum_sq[k];
    const Eigen::Vector3d rms = (total / double(o.runs)).cwiseSqrt();
    out.position_rms_m.push_back(rms);
    out.horizontal_rms_m.push_back(std::hypot(rms.x(), rms.y()));
  }
  return out;
}

}  // namespace isu
