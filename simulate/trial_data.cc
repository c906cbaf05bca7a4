#include "simulate/trial_data.h"

#include <cmath>

#include <Eigen/Geometry>

#include "simulate/ar1_sums.h"
#include "simulate/calibration_errors.h"
#include "simulate/gauss_markov.h"
#include "simulate/pulse_counter.h"

namespace isu {
namespace {

double quantize(double x, double quantum) { return quantum > 0.0 ? quantum * std::round(x / quantum) : x; }

// 1 / quantum, or 0 without quantization (the count error is then 0 quanta).
double inverse_or_zero(double quantum) { return quantum > 0.0 ? 1.0 / quantum : 0.0; }

// The HF tilt integrals over one interval about north (first) and east (second).
struct HfIntegrator {
  const SimConfig& config;
  HfNoiseKind kind;
  GaussMarkovInterval interval;
  int substeps = 1;
  double h = 0.0, a = 0.0, innovation = 0.0;
  Ar1Runs runs{0.0, 0.0};

  HfIntegrator(const SimConfig& c, HfNoiseKind k, double D)
      : config(c), kind(k), interval(c.lab.hf, D) {
    if (kind == HfNoiseKind::kNonGaussian) {
      // The non-Gaussian variant replaces values of the filter's output sequence, so it is
      // defined on that sequence, at its sample interval h.
      substeps = std::max(1, int(std::lround(D / c.lab.nongaussian.step_s)));
      h = D / substeps;
      a = std::exp(-h / c.lab.hf.tau_s);
      innovation = c.lab.hf.sigma * std::sqrt(1.0 - a * a);
      runs = Ar1Runs(a, c.lab.hf.sigma);
    }
  }

  // The integral over one interval; x is the filter's state (the next unsummed value).
  double integrate(double& x, RandomStream& rng) const {
    if (kind == HfNoiseKind::kGaussian) return interval.step(x, rng);
    const auto& ng = config.lab.nongaussian;
    double sum = 0.0;
    // Jump from one replaced value to the next: the run of kept values between them is summed
    // exactly (ar1_sums.h), the replaced value is added in place of the filter's, and the
    // filter steps on from its own value. Near a = 1 the closed forms lose digits: step.
    if (1.0 - a < 1e-6 || ng.probability <= 0.0 || ng.probability >= 1.0) {
      for (int i = 0; i < substeps; ++i) {
        const double value = rng.uniform() < ng.probability ? ng.mean_rad + ng.sd_rad * rng.normal() : x;
        sum += value;
        x = a * x + innovation * rng.normal();
      }
      return h * sum;
    }
    const double log_keep = std::log1p(-ng.probability);
    int i = 0;
    while (i < substeps) {
      // Kept values before the next replacement: geometric, P(g) = (1 - p)^g p.
      const double g = std::floor(std::log(1.0 - rng.uniform()) / log_keep);
      if (g >= double(substeps - i)) {
        runs.run(substeps - i, x, sum, rng);
        break;
      }
      runs.run(int(g), x, sum, rng);
      i += int(g);
      sum += ng.mean_rad + ng.sd_rad * rng.normal();  // the replaced value
      x = a * x + innovation * rng.normal();           // the filter goes on from its own
      ++i;
    }
    return h * sum;
  }
};

}  // namespace

ScenarioSetup make_scenario(const SimConfig& config, const Mat3& T0, const Window& window, int steps,
                            const Quantization& q, HfNoiseKind noise) {
  ScenarioSetup s;
  s.config = &config;
  s.T0 = T0;
  s.window = window;
  s.steps = steps;
  s.quantization = q;
  s.noise = noise;
  const double total = steps * window.K * window.dt_s;
  s.t_first_s = config.lab.data_phase == DataPhase::kCentred ? -0.5 * total : 0.0;
  for (int i = 0; i < s.intervals(); ++i) {
    const double a = s.t_first_s + i * window.dt_s;
    s.motion.push_back(integrate_interval(config.lab.motion, a, a + window.dt_s));
  }
  for (int j = 0; j < steps; ++j)
    s.RL_at_prediction.push_back(config.lab.motion.level_to_earth(s.window_end_s(j) + config.prediction_delay_s));
  if (config.sensors.calibration_errors)
    s.calibration_sqrt = component_error_sqrt(*config.sensors.calibration_errors, T0, config.earth);
  s.gyro_noise_interval.emplace(config.sensors.gyro_noise, window.dt_s);
  s.accel_noise_interval.emplace(config.sensors.accel_noise, window.dt_s);
  return s;
}

TrialData simulate_trial(const ScenarioSetup& s, RandomStream& rng) {
  TrialData out;
  simulate_trial(s, rng, out);
  return out;
}

void simulate_trial(const ScenarioSetup& s, RandomStream& rng, TrialData& out) {
  const SimConfig& c = *s.config;
  const double D = s.window.dt_s;
  const Vec3 g_E = c.earth.gravity_earth(), w_E = c.earth.earth_rate_earth();

  // The body's static misalignment (U, E, N components).
  const Vec3 eps(c.lab.static_azimuth_rad * rng.normal(), c.lab.static_tilt_rad * rng.normal(),
                 c.lab.static_tilt_rad * rng.normal());
  const double eps_angle = eps.norm();
  const Mat3 T_static =
      (eps_angle > 0.0 ? Eigen::AngleAxisd(eps_angle, eps / eps_angle).toRotationMatrix() : Mat3::Identity()) * s.T0;
  const Mat3 Bt = T_static.transpose();

  Eigen::Matrix<double, 6, 1> cal_rate = Eigen::Matrix<double, 6, 1>::Zero();
  if (s.calibration_sqrt) {
    Eigen::Matrix<double, 6, 1> z;
    for (int k = 0; k < 6; ++k) z[k] = rng.normal();
    cal_rate = *s.calibration_sqrt * z;
  }

  const HfIntegrator hf(c, s.noise, D);
  const GaussMarkovInterval& gyro_noise = *s.gyro_noise_interval;
  const GaussMarkovInterval& accel_noise = *s.accel_noise_interval;
  double hf_state[2] = {c.lab.hf.stationary_draw(rng), c.lab.hf.stationary_draw(rng)};  // north, east
  double gyro_state[3], accel_state[3];
  for (int k = 0; k < 3; ++k) {
    gyro_state[k] = c.sensors.gyro_noise.stationary_draw(rng);
    accel_state[k] = c.sensors.accel_noise.stationary_draw(rng);
  }

  const int n = s.intervals();
  out.accel.resize(3 * n);
  out.gyro.resize(3 * n);
  out.east_gyro_quanta.assign(std::size_t(s.steps), 0.0);
  const Vec3 east_per_quantum = inverse_or_zero(s.quantization.gyro_quantum_rad) * (s.T0.transpose() * Vec3::UnitY());  // earth (U, E, N)
  const bool counter = c.sensors.quantization_mode == QuantizationMode::kCounter;
  // The counters' initial residuals, uniform over one quantum, per instrument. They are drawn
  // in either mode, so a trial's inputs are the same in both (common random numbers).
  const double qa = s.quantization.accel_quantum_m_s, qg = s.quantization.gyro_quantum_rad;
  double phase[6];
  for (int k = 0; k < 3; ++k) {  // the order of the draws: accelerometer k, then gyro k
    phase[2 * k] = rng.uniform();
    phase[2 * k + 1] = rng.uniform();
  }
  PulseCounter accel_counter[3] = {{qa, qa * phase[0]}, {qa, qa * phase[2]}, {qa, qa * phase[4]}};
  PulseCounter gyro_counter[3] = {{qg, qg * phase[1]}, {qg, qg * phase[3]}, {qg, qg * phase[5]}};
  for (int i = 0; i < n; ++i) {
    const auto& m = s.motion[std::size_t(i)];
    Vec3 dv = Bt * (m.RLt * g_E), dth = Bt * (m.RLt * w_E);
    if (c.sensors.gyro_senses_lab_rotation) dth += Bt * m.rate_level;
    if (c.lab.hf.active()) {
      const double in = hf.integrate(hf_state[0], rng), ie = hf.integrate(hf_state[1], rng);
      const Vec3 tilt_integral = in * Vec3::UnitZ() + ie * Vec3::UnitY();  // about N and E
      dv += Bt * g_E.cross(tilt_integral);
      dth += Bt * w_E.cross(tilt_integral);
    }
    const double a = s.t_first_s + i * D, b = a + D;
    for (const auto& tr : c.lab.translation)
      dv += Bt * tr.direction_earth *
            (tr.amplitude_m_s2 / tr.omega_rad_s *
             (std::cos(tr.omega_rad_s * a + tr.phase_rad) - std::cos(tr.omega_rad_s * b + tr.phase_rad)));
    for (int k = 0; k < 3; ++k) {
      if (c.sensors.gyro_noise.active()) dth[k] += gyro_noise.step(gyro_state[k], rng);
      if (c.sensors.accel_noise.active()) dv[k] += accel_noise.step(accel_state[k], rng);
    }
    dv += D * cal_rate.head<3>();
    dth += D * cal_rate.tail<3>();
    for (int k = 0; k < 3; ++k) {
      if (counter) {  // a pulse counter: the whole pulses emitted in the interval, the residual carried
        out.accel[3 * i + k] = accel_counter[k].count(dv[k]);
        out.gyro[3 * i + k] = gyro_counter[k].count(dth[k]);
      } else {  // the source: each interval's integral divided by the quantum, rounded, multiplied back
        out.accel[3 * i + k] = quantize(dv[k], s.quantization.accel_quantum_m_s);
        out.gyro[3 * i + k] = quantize(dth[k], s.quantization.gyro_quantum_rad);
      }
      out.east_gyro_quanta[std::size_t(i / s.window.K)] += east_per_quantum[k] * (out.gyro[3 * i + k] - dth[k]);
    }
  }
  // The prior's centre: drawn last, so that every other draw of the trial is the same either way.
  out.prior_centre_offset.setZero();
  if (c.prior.centre == EstimatorPrior::Centre::kDrawn) {
    const Vec3 d(c.prior.azimuth_sigma_rad * rng.normal(), c.prior.tilt_sigma_rad * rng.normal(), c.prior.tilt_sigma_rad * rng.normal());
    const double angle = d.norm();
    const Mat3 centre = (angle > 0.0 ? Eigen::AngleAxisd(angle, d / angle).toRotationMatrix() : Mat3::Identity()) * T_static;
    out.prior_centre_offset.head<3>() = centre.transpose() * g_E - s.T0.transpose() * g_E;
    out.prior_centre_offset.tail<3>() = centre.transpose() * w_E - s.T0.transpose() * w_E;
  }
  out.T_true_at_prediction.resize(std::size_t(s.steps));
  for (int j = 0; j < s.steps; ++j) out.T_true_at_prediction[std::size_t(j)] = s.RL_at_prediction[std::size_t(j)] * T_static;
}

}  // namespace isu
