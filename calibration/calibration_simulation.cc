#include "calibration/calibration_simulation.h"

#include <cmath>

#include "calibration/calibration_model.h"
#include "models/random_stream.h"

namespace isu {
namespace {

// The caltime noise one-sigma of the average over dt for a sensor whose input axis makes
// the given angle with the vertical (vertical within 45 deg, else horizontal; turning: horizontal).
double noise_sigma_counts(const CalibrationPlan& plan, const PlanPosition& p, const InstrumentSpec& inst, bool gyro,
                          const Vec3& input_axis_body, double dt, const CaltimeSpectra& spectra, NoiseSigmaMemo* memo) {
  const Vec3 up_body = p.T_mount.transpose() * Vec3::UnitX();
  const SensorAxis axis =
      p.rate_rad_s == 0.0 && std::abs(up_body.dot(input_axis_body)) > std::sqrt(0.5) ? SensorAxis::kVertical : SensorAxis::kHorizontal;
  const auto key = std::make_tuple(gyro, int(axis), dt);
  if (memo)
    if (const auto it = memo->counts.find(key); it != memo->counts.end()) return it->second;
  CaltimeConditions c;
  c.spec = inst;
  c.earth = plan.earth;
  const CoefficientErrors e =
      noise_errors(c, spectra, gyro ? Sensor::kGyro : Sensor::kAccelerometer, axis, BubbleModel::kNone, KernelChoice::kExact, dt);
  const double counts = gyro ? e.beta1_deg_h * unit::kDegPerHour * dt / inst.gyro_pulse_weight_rad
                             : e.beta4_g * unit::kStandardGravity * dt * inst.accel_pulses_per_s_per_mps2;
  if (memo) memo->counts[key] = counts;
  return counts;
}

}  // namespace

ReadingSigmas reading_sigmas(const CalibrationPlan& plan, const PlanPosition& p, const InstrumentSpec& inst,
                             const CaltimeSpectra* noise, bool quantization, double dt, NoiseSigmaMemo* memo) {
  ReadingSigmas s;
  // A count read from a random phase errs by -f or 1 - f (f the fractional part of the true
  // count, in units of the resolution): variance f (1 - f), 1/6 on average. Gyro: whole
  // pulses; accelerometer: two strings, each to 0.1 pulse: 2 x 0.01 / 6.
  // An instrument without a pulse output has no count quantization (its counts are isu's
  // bookkeeping weight, simulate-calibration reads them unrounded).
  const double qg = quantization && inst.gyro_pulse_output ? 1.0 / 6.0 : 0.0;
  const double qa = quantization && inst.accel_pulse_output ? 2.0 * 0.01 / 6.0 : 0.0;
  for (int k = 0; k < 3; ++k) {
    double ng = 0.0, na = 0.0;
    if (noise) {
      ng = noise_sigma_counts(plan, p, inst, true, inst.mounting.gyro[std::size_t(k)].input, dt, *noise, memo);
      na = noise_sigma_counts(plan, p, inst, false, inst.mounting.accel[std::size_t(k)].input, dt, *noise, memo);
    }
    // A floor keeps whitening finite for exact (unquantized, noiseless) readings.
    s.gyro[std::size_t(k)] = std::sqrt(qg + ng * ng + 1e-12);
    s.accel[std::size_t(k)] = std::sqrt(qa + na * na + 1e-12);
  }
  return s;
}

CalibrationReadings simulate_readings(const CalibrationPlan& plan, const InstrumentSpec& instrument, const Eigen::VectorXd& truth_display,
                                      const SimulationOptions& o) {
  CalibrationReadings r;
  r.plan = plan;
  r.instrument = instrument;
  r.noise = o.noise;
  r.quantized = o.quantization;
  r.laboratory = o.laboratory;
  r.truth = truth_display;
  r.spectra = o.spectra ? o.spectra : default_noise_spectra(o.noise, "SimulationOptions.spectra");
  const std::optional<CaltimeSpectra>& spectra = r.spectra;
  const Eigen::VectorXd truth = display_to_si(truth_display);
  // isu's own stream (models/random_stream.h), not std::normal_distribution, whose numbers differ
  // between standard libraries: the same seed gives the same readings everywhere.
  RandomStream rng(o.seed, 0);
  NoiseSigmaMemo memo;
  for (const auto& p : r.plan.positions) {
    PositionReadings pr;
    pr.name = p.name;
    const double clock = std::round(p.data_time_s * r.plan.clock_hz);
    pr.clock_counts = clock;
    const double dt = clock / r.plan.clock_hz;  // the data time the counters actually span
    const PositionEnvironment env = position_environment(r.plan, p);
    const ReadingSigmas noise = reading_sigmas(r.plan, p, instrument, spectra ? &*spectra : nullptr, false, dt, &memo);
    for (int k = 0; k < 3; ++k) {
      const GyroCoefficients<double> cg = truth.segment<kGyroTermCount>(gyro_index(k, 0));
      double pulses = predicted_gyro_pulses(env, instrument, k, cg, dt);
      if (spectra) pulses += noise.gyro[std::size_t(k)] * rng.normal();
      if (o.quantization) {
        const double phi = rng.uniform();
        pulses = std::floor(phi + pulses) - std::floor(phi);
      }
      pr.gyro_pulses[std::size_t(k)] = pulses;

      const AccelCoefficients<double> ca = truth.segment<kAccelTermCount>(accel_index(k, 0));
      double diff = predicted_accel_difference(env, instrument, k, ca, dt);
      if (spectra) diff += noise.accel[std::size_t(k)] * rng.normal();
      double n1 = (r.accel_string_bias_hz * dt) - diff / 2.0, n2 = (r.accel_string_bias_hz * dt) + diff / 2.0;
      if (o.quantization) {
        n1 = std::round(10.0 * n1 + rng.uniform() - 0.5) / 10.0;
        n2 = std::round(10.0 * n2 + rng.uniform() - 0.5) / 10.0;
      }
      pr.accel_n1[std::size_t(k)] = n1;
      pr.accel_n2[std::size_t(k)] = n2;
    }
    r.positions.push_back(pr);
  }
  return r;
}

}  // namespace isu
