#include "calibration/log_readings.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "calibration/calibration_model.h"
#include "calibration/calibration_simulation.h"
#include "models/input_error.h"
#include "models/random_stream.h"
#include "models/units.h"

namespace isu {
namespace {

// The body's state at one instant of the simulated log.
struct Pose {
  Mat3 T;      // body to earth
  Vec3 w_body; // angular rate of the body (earth rate included)
};

Pose position_pose(const CalibrationPlan& plan, const PlanPosition& p, double t_local) {
  const Mat3 T = p.orientation_at(t_local);
  return {T, T.transpose() * plan.earth.earth_rate_earth() + p.rate_rad_s * p.rotary_axis_body};
}

std::string angle_deg(double rad) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f deg", rad / unit::kDeg);
  return b;
}

// The body direction of gravity measured in a window: each accelerometer's pulse rate over D1 along its
// input axis (the nominal model: enough to tell one position from another).
Vec3 measured_up_body(const ImuLog& log, std::size_t b, std::size_t e, const InstrumentSpec& inst) {
  Vec3 v = Vec3::Zero();
  for (int k = 0; k < 3; ++k) {
    const double mean = log.accel.col(k).segment(Eigen::Index(b), Eigen::Index(e - b)).mean();
    const double a = log.accel_counts ? mean / inst.accel_pulses_per_s_per_mps2 : mean;
    v += a * inst.mounting.accel[std::size_t(k)].input;
  }
  return v.normalized();
}

// The sum of a channel over samples [b, e) in counts (pulses), and its one-sigma from the samples'
// successive differences (white noise: var(sum) = N sigma^2 dt^2; differences ignore a slow signal).
std::pair<double, double> sum_and_sigma(const ImuLog& log, int k, bool gyro, std::size_t b, std::size_t e, const InstrumentSpec& inst) {
  const auto& x = gyro ? log.gyro : log.accel;
  const bool counts = gyro ? log.gyro_counts : log.accel_counts;
  // Pulses per unit of the channel: 1 for counts, 1 / pulse weight (gyro) or D1 (accelerometer) for units.
  const double per = counts ? 1.0 : (gyro ? 1.0 / inst.gyro_pulse_weight_rad : inst.accel_pulses_per_s_per_mps2);
  double sum = 0.0, diff2 = 0.0, dt2 = 0.0;
  for (std::size_t i = b; i < e; ++i) {
    const double dt = i > 0 ? log.t_s[i] - log.t_s[i - 1] : log.t_s[1] - log.t_s[0];
    sum += x(Eigen::Index(i), k) * dt;
    dt2 += dt * dt;
    if (i + 1 < e) {
      const double d = x(Eigen::Index(i + 1), k) - x(Eigen::Index(i), k);
      diff2 += d * d;
    }
  }
  const double n = double(e - b);
  const double var_sample = n > 1 ? diff2 / (2.0 * (n - 1.0)) : 0.0;
  return {sum * per, std::sqrt(var_sample * dt2) * per};
}

}  // namespace

bool LogSimulationOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(sample_rate_hz >= 1.0 && sample_rate_hz <= 10000.0))
    return fail("LogSimulationOptions.sample_rate_hz: " + format_number(sample_rate_hz) + "; allowed: 1 to 10000 Hz");
  if (!(margin_s >= 1.0 && margin_s <= 600.0)) return fail("LogSimulationOptions.margin_s: " + format_number(margin_s) + "; allowed: 1 to 600 s");
  if (!(transition_s >= 1.0 && transition_s <= 600.0))
    return fail("LogSimulationOptions.transition_s: " + format_number(transition_s) + "; allowed: 1 to 600 s");
  return true;
}

ImuLog simulate_log(const CalibrationPlan& plan, const InstrumentSpec& inst, const Eigen::VectorXd& truth_display,
                    const LogSimulationOptions& o) {
  if (std::string why; !o.IsValid(&why)) throw InputError("", why);
  const Eigen::VectorXd truth = display_to_si(truth_display);
  const std::optional<CaltimeSpectra> spectra = o.spectra ? o.spectra : default_noise_spectra(o.noise, "LogSimulationOptions.spectra");
  const double dt = 1.0 / o.sample_rate_hz;
  std::size_t total = 0;
  for (const auto& p : plan.positions) total += std::size_t(std::ceil((p.data_time_s + 2.0 * o.margin_s + o.transition_s) / dt)) + 2;
  if (double(total) > 5e8) throw InputError("--log-rate", "the log would hold " + format_number(double(total)) + " samples; allowed: at most 5e8");
  ImuLog log;
  log.source = "simulated from " + plan.name;
  log.gyro_counts = log.accel_counts = true;
  log.gyro_unit = log.accel_unit = "counts/s";
  log.t_s.reserve(total);
  std::vector<std::array<double, 6>> rows;
  rows.reserve(total);
  RandomStream rng(o.seed, 7);
  double t = 0.0;
  std::array<double, 6> sigma_sample{};  // per-sample one-sigma (pulses), the current position's
  const auto emit = [&](const Pose& pose) {
    std::array<double, 6> r{};
    const Vec3 a_body = pose.T.transpose() * plan.earth.gravity_earth();
    for (int k = 0; k < 3; ++k) {
      const GyroCoefficients<double> cg = truth.segment<kGyroTermCount>(gyro_index(k, 0));
      const AccelCoefficients<double> ca = truth.segment<kAccelTermCount>(accel_index(k, 0));
      r[std::size_t(k)] = gyro_pulse_rate<double>(inst.mounting.gyro[std::size_t(k)], cg, inst.gyro_pulse_weight_rad, a_body, pose.w_body) +
                          sigma_sample[std::size_t(k)] / dt * rng.normal();
      r[std::size_t(3 + k)] = accel_pulse_rate<double>(inst.mounting.accel[std::size_t(k)], ca, inst.accel_pulses_per_s_per_mps2, a_body) +
                              sigma_sample[std::size_t(3 + k)] / dt * rng.normal();
    }
    log.t_s.push_back(t);
    rows.push_back(r);
    t += dt;
  };
  Mat3 last = plan.positions.front().orientation_at(-o.margin_s);
  NoiseSigmaMemo memo;
  for (std::size_t i = 0; i < plan.positions.size(); ++i) {
    const PlanPosition& p = plan.positions[i];
    // Noise: white per sample, so that a reading summed over the data time has the model's one-sigma.
    const std::size_t n_data = std::size_t(std::lround(p.data_time_s / dt));
    const ReadingSigmas s = reading_sigmas(plan, p, inst, spectra ? &*spectra : nullptr, false, p.data_time_s, &memo);
    for (int k = 0; k < 3; ++k) {
      sigma_sample[std::size_t(k)] = spectra ? s.gyro[std::size_t(k)] / std::sqrt(double(n_data)) : 0.0;
      sigma_sample[std::size_t(3 + k)] = spectra ? s.accel[std::size_t(k)] / std::sqrt(double(n_data)) : 0.0;
    }
    if (i > 0) {  // the turn from the last pose to this position's first, at a constant body rate
      const Mat3 first = p.orientation_at(-o.margin_s);
      const Eigen::AngleAxisd turn(Mat3(last.transpose() * first));
      const std::size_t n = std::size_t(std::lround(o.transition_s / dt));
      for (std::size_t j = 0; j < n; ++j) {
        const double s_frac = (double(j) + 0.5) / double(n);
        const Mat3 T = last * Eigen::AngleAxisd(s_frac * turn.angle(), turn.axis()).toRotationMatrix();
        emit({T, T.transpose() * plan.earth.earth_rate_earth() + turn.axis() * (turn.angle() / o.transition_s)});
      }
    }
    const std::size_t n = std::size_t(std::lround((p.data_time_s + 2.0 * o.margin_s) / dt));
    for (std::size_t j = 0; j < n; ++j) emit(position_pose(plan, p, -o.margin_s + (double(j) + 0.5) * dt));
    last = p.orientation_at(-o.margin_s + double(n) * dt);
  }
  log.gyro.resize(Eigen::Index(rows.size()), 3);
  log.accel.resize(Eigen::Index(rows.size()), 3);
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      log.gyro(Eigen::Index(i), k) = rows[i][std::size_t(k)];
      log.accel(Eigen::Index(i), k) = rows[i][std::size_t(3 + k)];
    }
  return log;
}

void write_imu_log(const ImuLog& log, std::ostream& out) {
  out << "# " << log.source << ": increments per sample, gyro pulses and accelerometer pulse differences (increment:counts)\n";
  out << "t gx gy gz ax ay az\n";
  char line[512];
  for (std::size_t i = 0; i < log.size(); ++i) {
    const double dt = i > 0 ? log.t_s[i] - log.t_s[i - 1] : log.t_s[1] - log.t_s[0];
    const auto g = log.gyro.row(Eigen::Index(i)) * dt, a = log.accel.row(Eigen::Index(i)) * dt;
    std::snprintf(line, sizeof line, "%.6f %.17g %.17g %.17g %.17g %.17g %.17g\n", log.t_s[i], g[0], g[1], g[2], a[0], a[1], a[2]);
    out << line;
  }
}

LogReadings readings_from_log(const ImuLog& log, const CalibrationPlan& plan, const InstrumentSpec& inst,
                              const StaticOptions& detection) {
  LogReadings out;
  std::vector<double> multiples = detection.threshold_multiple ? std::vector<double>{*detection.threshold_multiple}
                                                                : std::vector<double>{3, 4, 5, 6, 8, 10};
  std::optional<InputError> last;
  for (double multiple : multiples) {
    try {
      out = LogReadings{};
      out.detection = detect_static_intervals(log, detection, multiple);
      const auto& iv = out.detection.intervals;
      const double ts = log.sample_time_s();
      CalibrationReadings& r = out.readings;
      r.plan = plan;
      r.instrument = inst;
      r.noise = NoiseModel::kNone;
      r.quantized = false;
      std::size_t next_static = 0, cursor = 0;  // the next unused interval, and the log position reached
      for (const auto& p : plan.positions) {
        const std::size_t n = std::size_t(std::lround(p.data_time_s / ts));
        std::size_t b = 0;
        const std::string where = "plan position \"" + excerpt(p.name) + "\"";
        if (p.rate_rad_s == 0.0) {
          if (next_static >= iv.size())
            throw InputError(where, "no static interval left in the log for it (" + std::to_string(iv.size()) +
                                        " found); allowed: a log with a static interval for every static position, in the plan's order");
          const StaticInterval& s = iv[next_static++];
          if (s.samples() < n)
            throw InputError(where, "its interval at " + format_number(s.t_begin_s, 5) + " s lasts " +
                                        format_number(s.t_end_s - s.t_begin_s, 4) + " s, less than the plan's data time " +
                                        format_number(p.data_time_s, 4) + " s");
          b = s.begin + (s.samples() - n) / 2;  // the centre of the interval
          cursor = s.end;
        } else {
          // A steady turn after the last position: samples whose rate is the table's, about its axis, within 2 %.
          const Vec3 expected = p.rate_rad_s * p.rotary_axis_body;
          std::size_t i = cursor, run_begin = cursor, run = 0;
          bool found = false;
          for (; i < log.size(); ++i) {
            Vec3 w = Vec3::Zero();
            for (int q = 0; q < 3; ++q) {
              const double v = log.gyro(Eigen::Index(i), q);
              w += (log.gyro_counts ? v * inst.gyro_pulse_weight_rad : v) * inst.mounting.gyro[std::size_t(q)].input;
            }
            if ((w - expected).norm() < 0.02 * expected.norm()) {
              if (run == 0) run_begin = i;
              ++run;
            } else {
              if (run >= n) {
                found = true;
                break;
              }
              run = 0;
            }
          }
          if (!found && run >= n) found = true;
          if (!found)
            throw InputError(where, "no steady turn of " + format_number(std::abs(p.rate_rad_s) / unit::kDeg, 4) + " deg/s about its axis for " +
                                        format_number(p.data_time_s, 4) + " s after " + format_number(log.t_s[std::min(cursor, log.size() - 1)], 6) +
                                        " s of the log; allowed: the plan's turning positions, in its order");
          b = run_begin + (run - n) / 2;
          cursor = run_begin + run;
          while (next_static < iv.size() && iv[next_static].begin < cursor) ++next_static;
        }
        if (p.rate_rad_s == 0.0) {
          const Vec3 up_plan = p.T_mount.transpose() * Vec3::UnitX();
          const Vec3 up_meas = measured_up_body(log, b, b + n, inst);
          const double angle = std::acos(std::clamp(up_plan.dot(up_meas), -1.0, 1.0));
          if (angle > 10.0 * unit::kDeg)
            throw InputError(where, "the interval at " + format_number(log.t_s[b], 6) + " s measures gravity " + angle_deg(angle) +
                                        " from the plan's up; allowed: within 10 deg (intervals in the plan's order)");
        }
        PositionReadings pr;
        pr.name = p.name;
        pr.clock_counts = double(n) * ts * plan.clock_hz;
        std::array<double, 3> gs{}, as{};
        for (int k = 0; k < 3; ++k) {
          const auto [g, gsig] = sum_and_sigma(log, k, true, b, b + n, inst);
          const auto [a, asig] = sum_and_sigma(log, k, false, b, b + n, inst);
          pr.gyro_pulses[std::size_t(k)] = g;
          const double base = r.accel_string_bias_hz * double(n) * ts;
          pr.accel_n1[std::size_t(k)] = base - a / 2.0;
          pr.accel_n2[std::size_t(k)] = base + a / 2.0;
          gs[std::size_t(k)] = gsig;
          as[std::size_t(k)] = asig;
        }
        pr.gyro_sigma_counts = gs;
        pr.accel_sigma_counts = as;
        r.positions.push_back(pr);
        out.windows_s.emplace_back(log.t_s[b], log.t_s[b + n - 1]);
      }
      return out;
    } catch (const InputError& e) {
      if (detection.threshold_multiple) throw;
      last = e;
    }
  }
  throw *last;
}

}  // namespace isu
