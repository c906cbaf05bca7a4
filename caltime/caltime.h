#pragma once
/// \file
/// Section 2.2 and Appendix A: calibration-coefficient errors against the data time dt.
///
/// Chart 2-1 / 2-2 (worst-case readout quantization, dP_G = 1 pulse, dP_A = 0.2 pulse):
///   beta1 = dtheta dP_G / dt                (gyro bias, unbalance, compliance; deg/h)
///   beta2 = beta1 / w_T                     (gyro scale factor, alignment, nonlinearity; w_T the table rate)
///   beta4 = dP_A / (D1 dt)                  (accelerometer bias; g)
///   beta3 = beta4 / g                       (accelerometer scale factor, alignment, D2 g, D3 g^2)
/// Chart 2-3 / 2-4 (noise, one-sigma): beta1 = sqrt(var of the averaged gyro input error), with
///   gyro:          P_in = P_n + cos^2(theta0) P_we + (W sin(theta0))^2 P_theta  
///   accelerometer: P_in = P_ae + (g sin(theta0))^2 P_theta                     
/// theta0: for the gyro the angle between earth rate and the input axis (vertical: the
/// colatitude; horizontal, input north: the latitude; 45 deg in the source), cos(theta0) = 1 for a
/// horizontal gyro (angular-velocity noise sensed) and 0 vertical; for the accelerometer
/// sin(theta0) = 1 horizontal, 0 vertical. P_we = (2 pi f)^2 P_theta. A bubble level (model1,
/// model2) corrects the tilt P_theta in the pickup terms; it does not remove the angular
/// velocity the gyro senses.
#include <optional>
#include <string>
#include <vector>

#include "caltime/noise_integral.h"
#include "models/earth.h"
#include "models/instrument_spec.h"
#include "models/spectrum.h"

#include <nlohmann/json_fwd.hpp>  // the readers and writers here take and give JSON; their files include json.hpp

namespace isu {

/// The kind of instrument a calibration-time curve is for.
enum class Sensor { kGyro, kAccelerometer };
/// The instrument's input axis: vertical or horizontal (Appendix A's two cases).
enum class SensorAxis { kVertical, kHorizontal };
/// The kernel of the averaged noise: the exact one or Appendix A.4's report approximation.
enum class KernelChoice { kExact, kReport };
/// "gyro" or "accelerometer".
const char* sensor_name(Sensor s);
/// "vertical" or "horizontal".
const char* axis_name(SensorAxis a);
/// "exact" or "report".
const char* kernel_name(KernelChoice k);
/// Every choice of each, in the order the tables list them ("all" or "both" in a list of choices).
inline const std::vector<Sensor> kAllSensors{Sensor::kGyro, Sensor::kAccelerometer};
inline const std::vector<SensorAxis> kAllAxes{SensorAxis::kVertical, SensorAxis::kHorizontal};  ///< Both axes, vertical first.
inline const std::vector<BubbleModel> kAllBubbles{BubbleModel::kNone, BubbleModel::kModel1, BubbleModel::kModel2};  ///< The three bubble models: none, model1, model2.
inline const std::vector<KernelChoice> kAllKernels{KernelChoice::kExact, KernelChoice::kReport};  ///< Both kernels, exact first.
/// The whole name, strictly (models/enum_names.h): an InputError naming `field` otherwise.
Sensor parse_sensor(const std::string& name, const std::string& field);
/// As parse_sensor, for an axis: "vertical" or "horizontal".
SensorAxis parse_axis(const std::string& name, const std::string& field);
/// As parse_sensor, for a bubble model: "none", "model1" or "model2".
BubbleModel parse_bubble(const std::string& name, const std::string& field);
/// As parse_sensor, for a kernel: "exact" or "report".
KernelChoice parse_kernel(const std::string& name, const std::string& field);

/// The noise spectra of the laboratory and of the instruments (Appendix A; isu.spectra/1), one-sided PSDs in SI.
struct CaltimeSpectra {
  Spectrum gyro_noise;                ///< (rad/s)^2/Hz
  Spectrum angular_displacement;      ///< rad^2/Hz
  Spectrum environment_acceleration;  ///< (m/s^2)^2/Hz: the laboratory's vibration
  bool sensor_dynamics = false;       ///< the source's curves: |Ts|^2 = 1
  double gyro_bandwidth_hz = 20.0;  ///< The gyro's bandwidth (Hz), above which its noise is not sensed.
  double accel_bandwidth_hz = 1000.0;  ///< The accelerometer's bandwidth (Hz).
  /// The accelerometer's own noise, (m/s^2)^2/Hz (the source has none): it adds to the laboratory's
  /// environment_acceleration.
  Spectrum accelerometer_noise;
  /// Whether the file gave the instrument noise (gyro_noise, accelerometer_noise) itself, rather
  /// than leaving the source's: a spec with its own noise terms may not be combined with those.
  ///@{
  /// Whether the file gave gyro_noise / accelerometer_noise.
  bool gyro_noise_given = false, accelerometer_noise_given = false;
  ///@}
};
/// The source's spectra: Table A-1's gyro noise, Appendix A's pier tilt and vibration.
CaltimeSpectra source_spectra();

/// Sensor k's own noise (0..2 gyros, 3..5 accelerometers): the spec's datasheet terms when the
/// spec has any for that kind, else the spectra's gyro_noise (the source's Table A-1 by default) or
/// accelerometer_noise. Both given is an InputError naming both, rather than a silent choice.
Spectrum instrument_noise(const InstrumentSpec& spec, const CaltimeSpectra& s, int sensor);
/// The same check alone: "" when the instrument noise has one source per kind, else the message.
std::string noise_source_conflict(const InstrumentSpec& spec, const CaltimeSpectra& s);
/// Reads an isu.spectra/1 file strictly; an InputError names `field` and the key.
CaltimeSpectra load_spectra(const std::string& path, const std::string& field = "spectra");
/// Parses an isu.spectra/1 object; `label` prefixes the field named in an InputError.
CaltimeSpectra parse_spectra(const nlohmann::json& j, const std::string& label);
/// The spectra as isu.spectra/1, in SI, read back by parse_spectra as exactly these (the instrument
/// noise parts only where the file gave them). A spectrum cut off below a frequency (zero_below_hz,
/// which no file gives) is a std::logic_error.
nlohmann::json spectra_to_json(const CaltimeSpectra& s);

/// A laboratory: "source" (Appendix A's pier tilt and vibration), "none" (a still pier), or an
/// isu.spectra/1 object (its angular_displacement and environment_acceleration; one that gives an
/// instrument's noise is refused: that comes from the spec). The instrument noise parts are the
/// source's Table A-1 (the budget's fallback for a spec without noise terms); `label` names it.
CaltimeSpectra laboratory_spectra(const nlohmann::json& laboratory, const std::string& label);
/// A laboratory parsed: which it is ("source", "none" or "file") and its spectra (laboratory_spectra:
/// the tilt and vibration, with the source's Table A-1 instrument parts).
struct LaboratoryNoise {
  std::string name = "source";  ///< "source", "none" or "file".
  CaltimeSpectra spectra = source_spectra();  ///< The laboratory's tilt and vibration, with the source's Table A-1 instrument parts.
};
/// "source", "none" or "file": which laboratory a laboratory's JSON form names.
std::string laboratory_name(const nlohmann::json& laboratory);
/// One line on a laboratory by its name: "the source's laboratory (Appendix A: pier tilt and vibration)", ...
std::string laboratory_description(const std::string& laboratory_name);
/// A laboratory written back: "source", "none", or (a file's) its tilt and vibration as isu.spectra/1.
nlohmann::json laboratory_to_json(const std::string& laboratory_name, const CaltimeSpectra& spectra);

/// The conditions of Section 2.2: the instrument, the site, the table rate and the readout resolutions.
struct CaltimeConditions {
  InstrumentSpec spec = default_instrument_spec();  ///< The instrument whose coefficient one-sigmas the curves are compared against.
  Earth earth = Earth::source_default();  ///< The site: latitude, earth rate and gravity.
  double table_rate_rad_s = 0.0;       ///< w_T; default 43200 deg/h (Chart 2-1)
  double gyro_readout_pulses = 1.0;    ///< Chart 2-1: dP_G = 1 pulse
  double accel_readout_pulses = 0.2;   ///< Chart 2-2: dP_A = 0.2 pulse (0.1 on each string)
  double report_level = 0.7;           ///< Appendix A.4's constant below 1/dt
  CaltimeConditions();

  /// The earth within its limits, a finite table rate zero or more, readout resolutions and the
  /// report level above 0, a non-negative finite one-sigma for every coefficient; `why` names the
  /// field (CaltimeConditions.table_rate_rad_s, ...). caltime_curve, shortest_dt and plan_time call it first.
  bool IsValid(std::string* why) const;
};

/// The four coefficient errors of Charts 2-1 to 2-4 at one data time.
struct CoefficientErrors {
  ///@{
  /// beta1 in deg/h, beta2 and beta3 dimensionless, beta4 in g.
  double beta1_deg_h = 0, beta2 = 0, beta3 = 0, beta4_g = 0;
  ///@}
};

/// One noise source's share of the averaged input-error variance, per data time.
struct VarianceContribution {
  std::string source;  ///< sensor_noise, angular_displacement, angular_velocity, environment_acceleration, g_pickup
  std::string unit;    ///< (deg/h)^2 for gyros, g^2 for accelerometers
  std::vector<double> variance;  ///< One variance per data time of the curve, in `unit`.
};

/// The coefficient errors of one sensor and axis against the data time (Charts 2-1 to 2-4).
struct CaltimeCurve {
  Sensor sensor;  ///< Gyro or accelerometer.
  SensorAxis axis;  ///< Vertical or horizontal input axis.
  BubbleModel bubble;  ///< The bubble-level model applied to the tilt.
  KernelChoice kernel;  ///< The noise kernel.
  std::vector<double> dt_s;  ///< The data times (s), one per point of the curve.
  std::vector<CoefficientErrors> quantization;  ///< worst case
  std::vector<CoefficientErrors> noise;         ///< one-sigma
  std::vector<VarianceContribution> contributions;  ///< Each noise source's variance per data time.
};

/// The curve at each data time in `dt_s` (s): quantization (worst case) and noise (one-sigma). Throws InputError for invalid conditions.
CaltimeCurve caltime_curve(const CaltimeConditions& c, const CaltimeSpectra& s, Sensor sensor, SensorAxis axis,
                           BubbleModel bubble, KernelChoice kernel, const std::vector<double>& dt_s);

/// Allan deviation of a curve's input noise at tau = dt (deg/h for gyros, g for accelerometers),
/// for comparison with a datasheet's Allan plot. It does not depend on the kernel.
std::vector<double> allan_deviation_curve(const CaltimeConditions& c, const CaltimeSpectra& s, Sensor sensor, SensorAxis axis,
                                          BubbleModel bubble, const std::vector<double>& tau_s);

/// The noise terms of one sensor and axis: (source name, spectrum in SI, weight) before the kernel.
struct NoiseTerm {
  std::string source;  ///< The source's name (sensor_noise, angular_displacement, ...).
  Spectrum spectrum;  ///< Its input-referred spectrum in SI, weighted.
};
/// The weighted noise terms of one sensor and axis (Appendix A's ).
std::vector<NoiseTerm> noise_terms(const CaltimeConditions& c, const CaltimeSpectra& s, Sensor sensor, SensorAxis axis,
                                   BubbleModel bubble);

/// beta1..beta4 at one dt: quantization (worst case) and noise (one-sigma).
CoefficientErrors quantization_errors(const CaltimeConditions& c, double dt_s);
/// The one-sigma coefficient errors from noise at one data time `dt_s` (s).
CoefficientErrors noise_errors(const CaltimeConditions& c, const CaltimeSpectra& s, Sensor sensor, SensorAxis axis,
                               BubbleModel bubble, KernelChoice kernel, double dt_s);

/// The shortest dt at which a coefficient error meets `target` (in the term's output unit:
/// deg/h for beta1, g for beta4, dimensionless for beta2, beta3), for quantization and for noise.
struct TargetResult {
  std::string term;  ///< "beta1", "beta2", "beta3" or "beta4".
  double target = 0;  ///< The target, in the term's output unit.
  ///@{
  /// empty: not reachable within 1e7 s
  std::optional<double> dt_quantization_s, dt_noise_s;
  ///@}
  std::optional<double> dt_s;                           ///< both met
};
/// The shortest data time at which `term` meets `target` (searched up to 1e7 s).
TargetResult shortest_dt(const CaltimeConditions& c, const CaltimeSpectra& s, Sensor sensor, SensorAxis axis,
                         BubbleModel bubble, KernelChoice kernel, const std::string& term, double target);
/// The value of `term` ("beta1".."beta4") in `e`; an InputError for another name.
double term_value(const CoefficientErrors& e, const std::string& term);

/// The total data time of a multi-position calibration plan: each position names a sensor, an
/// axis, a bubble model, a target "TERM=VALUE" and how many such positions the plan has; its data
/// time is the shortest dt that meets the target for both quantization and noise.
struct CaltimePlanPosition {
  std::string name;  ///< The position's name, as the plan file gives it.
  Sensor sensor = Sensor::kGyro;  ///< The instrument the position calibrates.
  SensorAxis axis = SensorAxis::kVertical;  ///< Its input axis.
  BubbleModel bubble = BubbleModel::kNone;  ///< The bubble-level model at that position.
  std::string term;  ///< The coefficient error to meet: "beta1".."beta4".
  double target = 0.0;  ///< in the term's output unit (deg/h, g, or dimensionless)
  int count = 1;  ///< How many such positions the plan has.
  TargetResult result;  ///< filled by plan_time
};
/// A multi-position calibration plan (an isu.caltime-plan file) and its total data time.
struct CaltimePlan {
  std::string name;  ///< The plan's name.
  std::vector<CaltimePlanPosition> positions;  ///< Its positions, in the file's order.
  double total_s = 0.0;  ///< sum of count x dt; infinite when a target cannot be met
};
/// Reads a plan file strictly; an InputError names `field` and the key.
CaltimePlan load_caltime_plan(const std::string& path, const std::string& field = "plan");
/// Fills each position's result and the plan's total_s.
void plan_time(const CaltimeConditions& c, const CaltimeSpectra& s, KernelChoice kernel, CaltimePlan& plan);
/// "beta1=0.01deg/h" -> ("beta1", 0.01); throws InputError naming `field`.
std::pair<std::string, double> parse_target(const std::string& text, const std::string& field);

/// Appendix A.4 writes each noise source's variance contribution as a + b/dt + c/dt^2 + d dt
/// (dt in seconds). These are those coefficients for one source, fitted exactly through four
/// data times in [dt_lo, dt_hi] (exact where the kernel's break 1/dt stays in one spectrum piece).
struct ContributionCoefficients {
  ///@{
  /// a, b, c and d of a + b/dt + c/dt^2 + d dt.
  double constant = 0, per_dt = 0, per_dt2 = 0, dt = 0;
  ///@}
};
/// The coefficients of one source's contribution, fitted through four data times in [dt_lo, dt_hi] (s).
ContributionCoefficients contribution_coefficients(const CaltimeConditions& c, const CaltimeSpectra& s, Sensor sensor,
                                                   SensorAxis axis, BubbleModel bubble, KernelChoice kernel,
                                                   const std::string& source, double dt_lo, double dt_hi);

}  // namespace isu
