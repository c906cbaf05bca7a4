#pragma once
// Section 2.2 and Appendix A: calibration-coefficient errors against the data time dt.
//
// Chart 2-1 / 2-2 (worst-case readout quantization, dP_G = 1 pulse, dP_A = 0.2 pulse):
//   beta1 = dtheta dP_G / dt                (gyro bias, unbalance, compliance; deg/h)
//   beta2 = beta1 / w_T                     (gyro scale factor, alignment, nonlinearity; w_T the table rate)
//   beta4 = dP_A / (D1 dt)                  (accelerometer bias; g)
//   beta3 = beta4 / g                       (accelerometer scale factor, alignment, D2 g, D3 g^2)
// Chart 2-3 / 2-4 (noise, one-sigma): beta1 = sqrt(var of the averaged gyro input error), with
//   gyro:          P_in = P_n + cos^2(theta0) P_we + (W sin(theta0))^2 P_theta  
//   accelerometer: P_in = P_ae + (g sin(theta0))^2 P_theta                     
// theta0: for the gyro the angle between earth rate and the input axis (vertical: the
// colatitude; horizontal, input north: the latitude; 45 deg in the source), cos(theta0) = 1 for a
// horizontal gyro (angular-velocity noise sensed) and 0 vertical; for the accelerometer
// sin(theta0) = 1 horizontal, 0 vertical. P_we = (2 pi f)^2 P_theta. A bubble level (model1,
// model2) corrects the tilt P_theta in the pickup terms; it does not remove the angular
// velocity the gyro senses.
#include <optional>
#include <string>
#include <vector>

#include "caltime/noise_integral.h"
#include "models/earth.h"
#include "models/instrument_spec.h"
#include "models/spectrum.h"

#include <nlohmann/json_fwd.hpp>  // the readers and writers here take and give JSON; their files include json.hpp

namespace isu {

enum class Sensor { kGyro, kAccelerometer };
enum class SensorAxis { kVertical, kHorizontal };
enum class KernelChoice { kExact, kReport };
const char* sensor_name(Sensor s);
const char* axis_name(SensorAxis a);
const char* kernel_name(KernelChoice k);
// Every choice of each, in the order the tables list them ("all" or "both" in a list of choices).
inline const std::vector<Sensor> kAllSensors{Sensor::kGyro, Sensor::kAccelerometer};
inline const std::vector<SensorAxis> kAllAxes{SensorAxis::kVertical, SensorAxis::kHorizontal};
inline const std::vector<BubbleModel> kAllBubbles{BubbleModel::kNone, BubbleModel::kModel1, BubbleModel::kModel2};
inline const std::vector<KernelChoice> kAllKernels{KernelChoice::kExact, KernelChoice::kReport};
// The whole name, strictly (models/enum_names.h): an InputError naming `field` otherwise.
Sensor parse_sensor(const std::string& name, const std::string& field);
SensorAxis parse_axis(const std::string& name, const std::string& field);
BubbleModel parse_bubble(const std::string& name, const std::string& field);
KernelChoice parse_kernel(const std::string& name, const std::string& field);

struct CaltimeSpectra {
  Spectrum gyro_noise;                // (rad/s)^2/Hz
  Spectrum angular_displacement;      // rad^2/Hz
  Spectrum environment_acceleration;  // (m/s^2)^2/Hz: the laboratory's vibration
  bool sensor_dynamics = false;       // the source's curves: |Ts|^2 = 1
  double gyro_bandwidth_hz = 20.0;
  double accel_bandwidth_hz = 1000.0;
  // The accelerometer's own noise, (m/s^2)^2/Hz (the source has none): it adds to the laboratory's
  // environment_acceleration.
  Spectrum accelerometer_noise;
  // Whether the file gave the instrument noise (gyro_noise, accelerometer_noise) itself, rather
  // than leaving the source's: a spec with its own noise terms may not be combined with those.
  bool gyro_noise_given = false, accelerometer_noise_given = false;
};
CaltimeSpectra source_spectra();

// Sensor k's own noise (0..2 gyros, 3..5 accelerometers): the spec's datasheet terms when the
// spec has any for that kind, else the spectra's gyro_noise (the source's Table A-1 by default) or
// accelerometer_noise. Both given is an InputError naming both, rather than a silent choice.
Spectrum instrument_noise(const InstrumentSpec& spec, const CaltimeSpectra& s, int sensor);
// The same check alone: "" when the instrument noise has one source per kind, else the message.
std::string noise_source_conflict(const InstrumentSpec& spec, const CaltimeSpectra& s);
CaltimeSpectra load_spectra(const std::string& path, const std::string& field = "spectra");
CaltimeSpectra parse_spectra(const nlohmann::json& j, const std::string& label);
// The spectra as isu.spectra/1, in SI, read back by parse_spectra as exactly these (the instrument
// noise parts only where the file gave them). A spectrum cut off below a frequency (zero_below_hz,
// which no file gives) is a std::logic_error.
nlohmann::json spectra_to_json(const CaltimeSpectra& s);

// A laboratory: "source" (Appendix A's pier tilt and vibration), "none" (a still pier), or an
// isu.spectra/1 object (its angular_displacement and environment_acceleration; one that gives an
// instrument's noise is refused: that comes from the spec). The instrument noise parts are the
// source's Table A-1 (the budget's fallback for a spec without noise terms); `label` names it.
CaltimeSpectra laboratory_spectra(const nlohmann::json& laboratory, const std::string& label);
// A laboratory parsed: which it is ("source", "none" or "file") and its spectra (laboratory_spectra:
// the tilt and vibration, with the source's Table A-1 instrument parts).
struct LaboratoryNoise {
  std::string name = "source";
  CaltimeSpectra spectra = source_spectra();
};
// "source", "none" or "file": which laboratory a laboratory's JSON form names.
std::string laboratory_name(const nlohmann::json& laboratory);
// One line on a laboratory by its name: "the source's laboratory (Appendix A: pier tilt and vibration)", ...
std::string laboratory_description(const std::string& laboratory_name);
// A laboratory written back: "source", "none", or (a file's) its tilt and vibration as isu.spectra/1.
nlohmann::json laboratory_to_json(const std::string& laboratory_name, const CaltimeSpectra& spectra);

struct CaltimeConditions {
  InstrumentSpec spec = default_instrument_spec();
  Earth earth = Earth::source_default();
  double table_rate_rad_s = 0.0;       // w_T; default 43200 deg/h (Chart 2-1)
  double gyro_readout_pulses = 1.0;    // Chart 2-1: dP_G = 1 pulse
  double accel_readout_pulses = 0.2;   // Chart 2-2: dP_A = 0.2 pulse (0.1 on each string)
  double report_level = 0.7;           // Appendix A.4's constant below 1/dt
  CaltimeConditions();

  // The earth within its limits, a finite table rate zero or more, readout resolutions and the
  // report level above 0, a non-negative finite one-sigma for every coefficient; `why` names the
  // field (CaltimeConditions.table_rate_rad_s, ...). caltime_curve, shortest_dt and plan_time call it first.
  bool IsValid(std::string* why) const;
};

struct CoefficientErrors {
  double beta1_deg_h = 0, beta2 = 0, beta3 = 0, beta4_g = 0;
};

struct VarianceContribution {
  std::string source;  // sensor_noise, angular_displacement, angular_velocity, environment_acceleration, g_pickup
  std::string unit;    // (deg/h)^2 for gyros, g^2 for accelerometers
  std::vector<double> variance;
};

struct CaltimeCurve {
  Sensor sensor;
  SensorAxis axis;
  BubbleModel bubble;
  KernelChoice kernel;
  std::vector<double> dt_s;
  std::vector<CoefficientErrors> quantization;  // worst case
  std::vector<CoefficientErrors> noise;         // one-sigma
  std::vector<VarianceContribution> contributions;
};

CaltimeCurve caltime_curve(const CaltimeConditions& c, const CaltimeSpectra& s, Sensor sensor, SensorAxis axis,
                           BubbleModel bubble, KernelChoice kernel, const std::vector<double>& dt_s);

// Allan deviation of a curve's input noise at tau = dt (deg/h for gyros, g for accelerometers),
// for comparison with a datasheet's Allan plot. It does not depend on the kernel.
std::vector<double> allan_deviation_curve(const CaltimeConditions& c, const CaltimeSpectra& s, Sensor sensor, SensorAxis axis,
                                          BubbleModel bubble, const std::vector<double>& tau_s);

// The noise terms of one sensor and axis: (source name, spectrum in SI, weight) before the kernel.
struct NoiseTerm {
  std::string source;
  Spectrum spectrum;
};
std::vector<NoiseTerm> noise_terms(const CaltimeConditions& c, const CaltimeSpectra& s, Sensor sensor, SensorAxis axis,
                                   BubbleModel bubble);

// beta1..beta4 at one dt: quantization (worst case) and noise (one-sigma).
CoefficientErrors quantization_errors(const CaltimeConditions& c, double dt_s);
CoefficientErrors noise_errors(const CaltimeConditions& c, const CaltimeSpectra& s, Sensor sensor, SensorAxis axis,
                               BubbleModel bubble, KernelChoice kernel, double dt_s);

// The shortest dt at which a coefficient error meets `target` (in the term's output unit:
// deg/h for beta1, g for beta4, dimensionless for beta2, beta3), for quantization and for noise.
struct TargetResult {
  std::string term;
  double target = 0;
  std::optional<double> dt_quantization_s, dt_noise_s;  // empty: not reachable within 1e7 s
  std::optional<double> dt_s;                           // both met
};
TargetResult shortest_dt(const CaltimeConditions& c, const CaltimeSpectra& s, Sensor sensor, SensorAxis axis,
                         BubbleModel bubble, KernelChoice kernel, const std::string& term, double target);
double term_value(const CoefficientErrors& e, const std::string& term);

// The total data time of a multi-position calibration plan: each position names a sensor, an
// axis, a bubble model, a target "TERM=VALUE" and how many such positions the plan has; its data
// time is the shortest dt that meets the target for both quantization and noise.
struct CaltimePlanPosition {
  std::string name;
  Sensor sensor = Sensor::kGyro;
  SensorAxis axis = SensorAxis::kVertical;
  BubbleModel bubble = BubbleModel::kNone;
  std::string term;
  double target = 0.0;  // in the term's output unit (deg/h, g, or dimensionless)
  int count = 1;
  TargetResult result;  // filled by plan_time
};
struct CaltimePlan {
  std::string name;
  std::vector<CaltimePlanPosition> positions;
  double total_s = 0.0;  // sum of count x dt; infinite when a target cannot be met
};
CaltimePlan load_caltime_plan(const std::string& path, const std::string& field = "plan");
void plan_time(const CaltimeConditions& c, const CaltimeSpectra& s, KernelChoice kernel, CaltimePlan& plan);
// "beta1=0.01deg/h" -> ("beta1", 0.01); throws InputError naming `field`.
std::pair<std::string, double> parse_target(const std::string& text, const std::string& field);

// Appendix A.4 writes each noise source's variance contribution as a + b/dt + c/dt^2 + d dt
// (dt in seconds). These are those coefficients for one source, fitted exactly through four
// data times in [dt_lo, dt_hi] (exact where the kernel's break 1/dt stays in one spectrum piece).
struct ContributionCoefficients {
  double constant = 0, per_dt = 0, per_dt2 = 0, dt = 0;
};
ContributionCoefficients contribution_coefficients(const CaltimeConditions& c, const CaltimeSpectra& s, Sensor sensor,
                                                   SensorAxis axis, BubbleModel bubble, KernelChoice kernel,
                                                   const std::string& source, double dt_lo, double dt_hi);

}  // namespace isu
