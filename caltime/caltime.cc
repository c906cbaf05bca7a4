#include "caltime/caltime.h"

#include <cmath>
#include <tuple>

#include <Eigen/QR>
#include <boost/math/tools/roots.hpp>
#include <nlohmann/json.hpp>

#include "models/datasheet_noise.h"
#include "models/enum_names.h"
#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/units.h"

namespace isu {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double variance(const Spectrum& P, double dt, KernelChoice k, double bw, double level) {
  NoiseIntegralOptions o;
  o.sensor_bandwidth_hz = bw;
  return k == KernelChoice::kExact ? average_variance(P, dt, o) : report_average_variance(P, dt, level, o);
}

// The largest power spectral density a segment may reach at its ends, in SI.
constexpr double kMaxSpectralDensitySi = 1e30;

Spectrum read_spectrum(const JsonObject& o, const std::string& name, Dimension expected, const char* examples) {
  o.allow_only({"unit", "segments", "terms", "first_order", "datasheet", "comment"});
  Spectrum s;
  s.name = name;
  if (o.has("segments") || o.has("terms") || o.has("first_order")) {
    const std::string unit_text = o.get_string("unit");
    const double unit_si = parse_quantity("1 " + unit_text, expected, o.path("unit"), examples);
    // "segments": the pieces of one spectrum, end to end; "terms": power laws that are summed (each a
    // process of its own, as isu writes a spectrum back), which may overlap.
    for (const char* key : {"segments", "terms"}) {
      if (!o.has(key)) continue;
      const bool pieces = std::string(key) == "segments";
      const auto& arr = o.raw(key);
      if (!arr.is_array()) throw InputError(o.path(key), std::string("expected an array of ") + key);
      const std::size_t first = s.segments.size();
      for (std::size_t i = 0; i < arr.size(); ++i) {
        const JsonObject seg(arr[i], o.path(std::string(key) + "[" + std::to_string(i) + "]"));
        seg.allow_only({"from", "to", "coefficient", "exponent"});
        PowerLawSegment p;
        p.f_lo_hz = seg.get_quantity("from", dim::kFrequency, "0 Hz");
        const auto& to = seg.raw("to");
        p.f_hi_hz = to.is_string() && to.get<std::string>() == "inf" ? kInf : seg.get_quantity("to", dim::kFrequency, "10 Hz, inf");
        // A missing exponent is refused rather than read as 0: white noise is "exponent": 0, said.
        p.exponent = seg.get_number("exponent", -10.0, 10.0);
        // coefficient in `unit` per Hz^exponent: f in Hz, so only the unit converts.
        p.coeff = seg.get_number("coefficient", 0.0, 1e30, unit_text + " per Hz^exponent") * unit_si;
        if (!(p.f_hi_hz > p.f_lo_hz))
          throw InputError(seg.path("to"), format_si(p.f_hi_hz, dim::kFrequency) + " is not above \"from\" (" +
                                               format_si(p.f_lo_hz, dim::kFrequency) + "); allowed: 0 <= from < to");
        if (p.f_lo_hz < 0.0)
          throw InputError(seg.path("from"), format_si(p.f_lo_hz, dim::kFrequency) + " is negative; allowed: 0 <= from < to");
        if (std::isinf(p.f_hi_hz) && p.exponent >= 1.0)
          throw InputError(seg.path("exponent"), "f^" + format_number(p.exponent) +
                                                     " up to inf has infinite power; allowed: an exponent below 1 up to inf, or a finite \"to\"");
        // The density at the segment's finite, non-zero ends is held to the coefficient's own range, so
        // that the integrals stay finite (f^-10 from 1e-30 Hz overflowed to an infinite Allan deviation).
        for (const double f : {p.f_lo_hz, p.f_hi_hz})
          if (f > 0.0 && std::isfinite(f) && p.coeff > 0.0 && !(p.coeff * std::pow(f, p.exponent) <= kMaxSpectralDensitySi))
            throw InputError(seg.path("coefficient"), "the density at " + format_si(f, dim::kFrequency) + " is " +
                                                          (std::isfinite(p.coeff * std::pow(f, p.exponent))
                                                               ? format_number(p.coeff * std::pow(f, p.exponent), 3)
                                                               : std::string("beyond a double")) +
                                                          " in SI (" +
                                                          si_unit(expected) + "); allowed: at most " +
                                                          format_number(kMaxSpectralDensitySi) + " at each end of a segment");
        // Segments are pieces of one spectrum: two that overlap would be summed there, which a
        // table of power laws never means (sums of processes are first_order or datasheet terms).
        for (std::size_t k = first; pieces && k < s.segments.size(); ++k) {
          const auto& q = s.segments[k];
          if (p.f_lo_hz < q.f_hi_hz && q.f_lo_hz < p.f_hi_hz)
            throw InputError(seg.path("from"), "this segment (" + format_si(p.f_lo_hz, dim::kFrequency) + " to " +
                                                   format_si(p.f_hi_hz, dim::kFrequency) + ") overlaps segments[" + std::to_string(k) +
                                                   "] (" + format_si(q.f_lo_hz, dim::kFrequency) + " to " +
                                                   format_si(q.f_hi_hz, dim::kFrequency) +
                                                   "); allowed: segments that meet end to end without overlapping");
        }
        s.segments.push_back(p);
      }
    }
    if (o.has("first_order")) {
      const auto& arr = o.raw("first_order");
      if (!arr.is_array()) throw InputError(o.path("first_order"), "expected an array");
      for (std::size_t i = 0; i < arr.size(); ++i) {
        const JsonObject t(arr[i], o.path("first_order[" + std::to_string(i) + "]"));
        t.allow_only({"level", "corner"});
        FirstOrderTerm f{t.get_number("level", 0.0, 1e30, unit_text) * unit_si, t.get_quantity("corner", dim::kFrequency, "0.01 Hz")};
        if (!(f.corner_hz > 0.0))
          throw InputError(t.path("corner"), format_si(f.corner_hz, dim::kFrequency) + "; allowed: a corner frequency above 0 Hz");
        s.first_order.push_back(f);
      }
    }
  }
  if (o.has("datasheet")) {
    const JsonObject d = o.child("datasheet");
    const bool rate = expected == dim::kRatePsd;
    if (!rate && expected != dim::kAccelPsd)
      throw InputError(o.path("datasheet"), "datasheet terms describe a gyro or an accelerometer noise, not an angular displacement");
    d.allow_only(datasheet_noise_keys(rate));
    const DatasheetNoise n = read_datasheet_noise(d, rate);
    const Spectrum ds = spectrum_from_datasheet(n, s.name);
    s.segments.insert(s.segments.end(), ds.segments.begin(), ds.segments.end());
    s.first_order.insert(s.first_order.end(), ds.first_order.begin(), ds.first_order.end());
    s.random_walk = ds.random_walk;
  }
  return s;
}

// One spectrum as read_spectrum reads it: its power laws as summed "terms" (a datasheet's white
// noise and flicker overlap: they are sums of processes) and first-order terms, in the SI unit of
// `d`; the random walk as a datasheet term in `walk_unit`.
nlohmann::json spectrum_to_json(const Spectrum& s, Dimension d, const char* walk_unit) {
  if (s.zero_below_hz > 0.0) throw std::logic_error("spectra_to_json: " + s.name + " is cut off below a frequency, which isu.spectra/1 cannot say");
  const std::string unit = si_unit(d);
  nlohmann::json j;
  j["unit"] = unit;
  nlohmann::json terms = nlohmann::json::array();
  for (const auto& p : s.segments)
    terms.push_back({{"from", exact_quantity_text(p.f_lo_hz, "Hz")},
                     {"to", std::isinf(p.f_hi_hz) ? nlohmann::json("inf") : nlohmann::json(exact_quantity_text(p.f_hi_hz, "Hz"))},
                     {"coefficient", number_in_unit(p.coeff, unit)},
                     {"exponent", p.exponent}});
  j["terms"] = terms;
  if (!s.first_order.empty()) {
    nlohmann::json f = nlohmann::json::array();
    for (const auto& t : s.first_order) f.push_back({{"level", number_in_unit(t.level, unit)}, {"corner", exact_quantity_text(t.corner_hz, "Hz")}});
    j["first_order"] = f;
  }
  if (s.random_walk > 0.0) {
    if (walk_unit == nullptr) throw std::logic_error("spectra_to_json: " + s.name + " has a random walk, which only an instrument's noise has");
    j["datasheet"] = {{"rate_random_walk", exact_quantity_text(s.random_walk, walk_unit)}};
  }
  return j;
}

}  // namespace

nlohmann::json spectra_to_json(const CaltimeSpectra& s) {
  nlohmann::json j;
  j["schema"] = "isu.spectra/1";
  if (s.gyro_noise_given) j["gyro_noise"] = spectrum_to_json(s.gyro_noise, dim::kRatePsd, "rad/s/sqrt(s)");
  if (s.accelerometer_noise_given) j["accelerometer_noise"] = spectrum_to_json(s.accelerometer_noise, dim::kAccelPsd, "m/s^2/sqrt(s)");
  j["angular_displacement"] = spectrum_to_json(s.angular_displacement, dim::kAnglePsd, nullptr);
  j["environment_acceleration"] = spectrum_to_json(s.environment_acceleration, dim::kAccelPsd, "m/s^2/sqrt(s)");
  j["sensor_dynamics"] = {{"enabled", s.sensor_dynamics},
                          {"gyro_bandwidth", exact_quantity_text(s.gyro_bandwidth_hz, "Hz")},
                          {"accelerometer_bandwidth", exact_quantity_text(s.accel_bandwidth_hz, "Hz")}};
  return j;
}

namespace {

double sensor_bandwidth(const CaltimeSpectra& s, Sensor sensor) {
  return s.sensor_dynamics ? (sensor == Sensor::kGyro ? s.gyro_bandwidth_hz : s.accel_bandwidth_hz) : 0.0;
}

// beta1, beta2 (gyro) or beta3, beta4 (accelerometer) from the one-sigma of the averaged input error.
CoefficientErrors errors_from_sigma(const CaltimeConditions& c, Sensor sensor, double sigma) {
  CoefficientErrors e;
  if (sensor == Sensor::kGyro) {
    e.beta1_deg_h = sigma / unit::kDegPerHour;
    e.beta2 = sigma / c.table_rate_rad_s;
  } else {
    e.beta4_g = sigma / unit::kStandardGravity;
    e.beta3 = sigma / c.earth.gravity_m_s2;
  }
  return e;
}

}  // namespace

const char* sensor_name(Sensor s) { return s == Sensor::kGyro ? "gyro" : "accelerometer"; }
const char* axis_name(SensorAxis a) { return a == SensorAxis::kVertical ? "vertical" : "horizontal"; }
const char* kernel_name(KernelChoice k) { return k == KernelChoice::kExact ? "exact" : "report"; }

Sensor parse_sensor(const std::string& name, const std::string& field) {
  return parse_enum<Sensor>(name, field, {Sensor::kGyro, Sensor::kAccelerometer}, sensor_name);
}
SensorAxis parse_axis(const std::string& name, const std::string& field) {
  return parse_enum<SensorAxis>(name, field, {SensorAxis::kVertical, SensorAxis::kHorizontal}, axis_name);
}
BubbleModel parse_bubble(const std::string& name, const std::string& field) {
  return parse_enum<BubbleModel>(name, field, {BubbleModel::kNone, BubbleModel::kModel1, BubbleModel::kModel2}, bubble_name);
}
KernelChoice parse_kernel(const std::string& name, const std::string& field) {
  return parse_enum<KernelChoice>(name, field, {KernelChoice::kExact, KernelChoice::kReport}, kernel_name);
}

CaltimeConditions::CaltimeConditions() : table_rate_rad_s(43200.0 * unit::kDegPerHour) {}

bool CaltimeConditions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& field, double value, const char* allowed) {
    if (why) *why = "CaltimeConditions." + field + ": " + format_number(value) + " is not allowed; allowed: " + allowed;
    return false;
  };
  try {
    validate(earth, "CaltimeConditions.earth.latitude_rad", "CaltimeConditions.earth.gravity_m_s2",
             "CaltimeConditions.earth.earth_rate_rad_s");
  } catch (const InputError& e) {
    if (why) *why = e.what();
    return false;
  }
  if (!(table_rate_rad_s >= 0.0) || !std::isfinite(table_rate_rad_s)) return fail("table_rate_rad_s", table_rate_rad_s, "finite, zero or more");
  if (!(gyro_readout_pulses > 0.0) || !std::isfinite(gyro_readout_pulses)) return fail("gyro_readout_pulses", gyro_readout_pulses, "finite, above 0");
  if (!(accel_readout_pulses > 0.0) || !std::isfinite(accel_readout_pulses)) return fail("accel_readout_pulses", accel_readout_pulses, "finite, above 0");
  if (!(report_level > 0.0) || !std::isfinite(report_level)) return fail("report_level", report_level, "finite, above 0");
  return spec.IsValid(why, "CaltimeConditions.spec.");
}

namespace {
void require_valid(const CaltimeConditions& c) {
  if (std::string why; !c.IsValid(&why)) throw InputError("", why);
}
}  // namespace

CaltimeSpectra source_spectra() {
  CaltimeSpectra s;
  s.gyro_noise = source_gyro_noise();
  s.angular_displacement = source_angular_displacement();
  s.environment_acceleration = source_environment_acceleration();
  return s;  // no sensor dynamics (the source's curves), 20 Hz and 1000 Hz loops when they are turned on
}

CaltimeSpectra load_spectra(const std::string& path, const std::string& field) { return parse_spectra(read_json_file(path, field), path); }

CaltimeSpectra parse_spectra(const nlohmann::json& j, const std::string& path) {
  const JsonObject root(j, path);
  root.allow_only({"schema", "comment", "gyro_noise", "accelerometer_noise", "angular_displacement", "environment_acceleration",
                   "sensor_dynamics"});
  if (root.has("schema") && root.get_string("schema") != "isu.spectra/1")
    throw InputError(root.path("schema"), "unknown schema; allowed: isu.spectra/1");
  CaltimeSpectra s = source_spectra();  // anything not given stays the source's
  if (root.has("gyro_noise")) {
    s.gyro_noise = read_spectrum(root.child("gyro_noise"), join_field(path, "gyro_noise"), dim::kRatePsd, "(deg/h)^2/Hz");
    s.gyro_noise_given = true;
  }
  if (root.has("accelerometer_noise")) {
    s.accelerometer_noise =
        read_spectrum(root.child("accelerometer_noise"), join_field(path, "accelerometer_noise"), dim::kAccelPsd, "g^2/Hz, (m/s^2)^2/Hz");
    s.accelerometer_noise_given = true;
  }
  if (root.has("angular_displacement"))
    s.angular_displacement = read_spectrum(root.child("angular_displacement"), join_field(path, "angular_displacement"), dim::kAnglePsd, "rad^2/Hz, arcsec^2/Hz");
  if (root.has("environment_acceleration"))
    s.environment_acceleration = read_spectrum(root.child("environment_acceleration"), join_field(path, "environment_acceleration"), dim::kAccelPsd, "g^2/Hz");
  if (root.has("sensor_dynamics")) {
    const JsonObject d = root.child("sensor_dynamics");
    d.allow_only({"enabled", "gyro_bandwidth", "accelerometer_bandwidth"});
    if (d.has("enabled")) {
      if (!d.raw("enabled").is_boolean()) throw InputError(d.path("enabled"), "expected true or false");
      s.sensor_dynamics = d.raw("enabled").get<bool>();
    }
    if (d.has("gyro_bandwidth")) s.gyro_bandwidth_hz = d.get_quantity("gyro_bandwidth", dim::kFrequency, "20 Hz");
    if (d.has("accelerometer_bandwidth"))
      s.accel_bandwidth_hz = d.get_quantity("accelerometer_bandwidth", dim::kFrequency, "1000 Hz");
    // The sensor's response is a first-order lag of this bandwidth: zero would pass nothing.
    for (const auto& [key, value] : {std::pair<const char*, double>{"gyro_bandwidth", s.gyro_bandwidth_hz},
                                     {"accelerometer_bandwidth", s.accel_bandwidth_hz}})
      if (!(value > 0.0))
        throw InputError(d.path(key), (d.has(key) ? excerpt(d.raw(key).dump()) + " (" + format_si(value, dim::kFrequency) + ")"
                                                     : format_si(value, dim::kFrequency)) +
                                          "; allowed: a bandwidth above 0 Hz");
  }
  return s;
}

std::string noise_source_conflict(const InstrumentSpec& spec, const CaltimeSpectra& s) {
  for (const InstrumentKind kind : {InstrumentKind::kGyro, InstrumentKind::kAccelerometer}) {
    const bool gyro = kind == InstrumentKind::kGyro;
    if (spec.has_instrument_noise(kind) && (gyro ? s.gyro_noise_given : s.accelerometer_noise_given))
      return std::string("the ") + kind_name(kind) + "s' own noise is given twice: by the spec (" + kind_name(kind) +
             ".datasheet noise terms) and by the spectra file (" + (gyro ? "gyro_noise" : "accelerometer_noise") +
             "); allowed: one of them (the spectra file then describes the laboratory only)";
  }
  return "";
}

CaltimeSpectra laboratory_spectra(const nlohmann::json& lab, const std::string& label) {
  CaltimeSpectra s = source_spectra();
  if (lab.is_string() && lab.get<std::string>() == "source") return s;
  if (lab.is_string() && lab.get<std::string>() == "none") {
    s.angular_displacement = Spectrum();
    s.environment_acceleration = Spectrum();
    return s;
  }
  if (!lab.is_object())
    throw InputError(label, excerpt(lab.dump()) + "; allowed: source (Appendix A's tilt and vibration), none, or a spectra file (isu.spectra/1)");
  const CaltimeSpectra file = parse_spectra(lab, label);
  // The instrument's own noise comes from its spec here: a laboratory file that gave one would
  // leave two noises for one instrument.
  if (file.gyro_noise_given || file.accelerometer_noise_given)
    throw InputError(join_field(label, file.gyro_noise_given ? "gyro_noise" : "accelerometer_noise"),
                     "given in a laboratory file; allowed: the laboratory's angular_displacement and environment_acceleration "
                     "(the instrument's noise comes from its spec with --noise spec; a whole spectra file is --noise FILE)");
  s.angular_displacement = file.angular_displacement;
  s.environment_acceleration = file.environment_acceleration;
  s.sensor_dynamics = file.sensor_dynamics;
  s.gyro_bandwidth_hz = file.gyro_bandwidth_hz;
  s.accel_bandwidth_hz = file.accel_bandwidth_hz;
  return s;
}

std::string laboratory_name(const nlohmann::json& lab) {
  if (lab.is_string() && (lab.get<std::string>() == "source" || lab.get<std::string>() == "none")) return lab.get<std::string>();
  return "file";
}

std::string laboratory_description(const std::string& name) {
  if (name == "source") return "the source's laboratory (Appendix A: pier tilt and vibration)";
  if (name == "none") return "a still laboratory (no pier tilt or vibration: --laboratory none)";
  return "the laboratory of a spectra file (its tilt and vibration)";
}

nlohmann::json laboratory_to_json(const std::string& name, const CaltimeSpectra& s) {
  if (name == "source" || name == "none") return name;
  CaltimeSpectra lab = s;  // its tilt and vibration only: the instrument's noise is the spec's
  lab.gyro_noise_given = lab.accelerometer_noise_given = false;
  return spectra_to_json(lab);
}

Spectrum instrument_noise(const InstrumentSpec& spec, const CaltimeSpectra& s, int sensor) {
  if (const std::string why = noise_source_conflict(spec, s); !why.empty()) throw InputError("", why);
  const bool gyro = sensor < 3;
  if (spec.has_instrument_noise(gyro ? InstrumentKind::kGyro : InstrumentKind::kAccelerometer)) return spec.instrument_noise(sensor);
  return gyro ? s.gyro_noise : s.accelerometer_noise;
}

std::vector<NoiseTerm> noise_terms(const CaltimeConditions& c, const CaltimeSpectra& s, Sensor sensor, SensorAxis axis,
                                   BubbleModel bubble) {
  const Spectrum tilt = apply_bubble(s.angular_displacement, bubble);
  const double phi = c.earth.latitude_rad;
  if (sensor == Sensor::kGyro) {
    const double sin_theta0 = axis == SensorAxis::kVertical ? std::cos(phi) : std::sin(phi);
    const double w = c.earth.earth_rate_rad_s * sin_theta0;
    // Instrument 1 of the kind stands for all three (a spec may give each its own noise: the budget uses each).
    std::vector<NoiseTerm> t = {{"sensor_noise", instrument_noise(c.spec, s, 0)}, {"angular_displacement", tilt.scaled(w * w)}};
    if (axis == SensorAxis::kHorizontal) t.push_back({"angular_velocity", s.angular_displacement.differentiated()});
    return t;
  }
  std::vector<NoiseTerm> t = {{"environment_acceleration", s.environment_acceleration}};
  if (const Spectrum own = instrument_noise(c.spec, s, 3); !own.empty()) t.insert(t.begin(), {"sensor_noise", own});
  if (axis == SensorAxis::kHorizontal) {
    const double g = c.earth.gravity_m_s2;
    t.push_back({"g_pickup", tilt.scaled(g * g)});
  }
  return t;
}

CoefficientErrors quantization_errors(const CaltimeConditions& c, double dt) {
  CoefficientErrors e;
  const double rate = c.spec.gyro_pulse_output ? c.spec.gyro_pulse_weight_rad * c.gyro_readout_pulses / dt : 0.0;  // rad/s
  e.beta1_deg_h = rate / unit::kDegPerHour;
  e.beta2 = rate / c.table_rate_rad_s;
  // Without a pulse output there is no readout quantization (its weight is bookkeeping only).
  const double accel = c.spec.accel_pulse_output ? c.accel_readout_pulses / (c.spec.accel_pulses_per_s_per_mps2 * dt) : 0.0;  // m/s^2
  e.beta4_g = accel / unit::kStandardGravity;
  e.beta3 = accel / c.earth.gravity_m_s2;
  return e;
}

CoefficientErrors noise_errors(const CaltimeConditions& c, const CaltimeSpectra& s, Sensor sensor, SensorAxis axis,
                               BubbleModel bubble, KernelChoice kernel, double dt) {
  const double bw = sensor_bandwidth(s, sensor);
  double var = 0.0;
  for (const auto& t : noise_terms(c, s, sensor, axis, bubble)) var += variance(t.spectrum, dt, kernel, bw, c.report_level);
  return errors_from_sigma(c, sensor, std::sqrt(var));
}

CaltimeCurve caltime_curve(const CaltimeConditions& c, const CaltimeSpectra& s, Sensor sensor, SensorAxis axis,
                           BubbleModel bubble, KernelChoice kernel, const std::vector<double>& dt_s) {
  require_valid(c);
  CaltimeCurve curve{sensor, axis, bubble, kernel, dt_s, {}, {}, {}};
  const double bw = sensor_bandwidth(s, sensor);
  const auto terms = noise_terms(c, s, sensor, axis, bubble);
  const double to_out = sensor == Sensor::kGyro ? unit::kDegPerHour : unit::kStandardGravity;
  for (const auto& t : terms)
    curve.contributions.push_back({t.source, sensor == Sensor::kGyro ? "(deg/h)^2" : "g^2", {}});
  for (double dt : dt_s) {
    curve.quantization.push_back(quantization_errors(c, dt));
    double var = 0.0;
    for (std::size_t i = 0; i < terms.size(); ++i) {
      const double v = variance(terms[i].spectrum, dt, kernel, bw, c.report_level);
      curve.contributions[i].variance.push_back(v / (to_out * to_out));
      var += v;
    }
    curve.noise.push_back(errors_from_sigma(c, sensor, std::sqrt(var)));
  }
  return curve;
}

std::vector<double> allan_deviation_curve(const CaltimeConditions& c, const CaltimeSpectra& s, Sensor sensor, SensorAxis axis,
                                          BubbleModel bubble, const std::vector<double>& tau_s) {
  NoiseIntegralOptions o;
  o.sensor_bandwidth_hz = sensor_bandwidth(s, sensor);
  const auto terms = noise_terms(c, s, sensor, axis, bubble);
  const double to_out = sensor == Sensor::kGyro ? unit::kDegPerHour : unit::kStandardGravity;
  std::vector<double> out;
  for (double tau : tau_s) {
    double avar = 0.0;
    for (const auto& t : terms) avar += allan_variance(t.spectrum, tau, o);
    out.push_back(std::sqrt(avar) / to_out);
  }
  return out;
}

double term_value(const CoefficientErrors& e, const std::string& term) {
  if (term == "beta1") return e.beta1_deg_h;
  if (term == "beta2") return e.beta2;
  if (term == "beta3") return e.beta3;
  if (term == "beta4") return e.beta4_g;
  throw InputError("target", "unknown term \"" + excerpt(term) + "\"; allowed: beta1 (deg/h), beta2, beta3, beta4 (g)");
}

std::pair<std::string, double> parse_target(const std::string& t, const std::string& field) {
  const auto eq = t.find('=');
  if (eq == std::string::npos) throw InputError(field, "expected TERM=VALUE, e.g. beta1=0.01deg/h or beta4=5e-6g");
  const std::string term = t.substr(0, eq), v = t.substr(eq + 1);
  double value = 0.0;
  if (term == "beta1") value = parse_quantity(v, dim::kAngularRate, field, "0.01 deg/h") / unit::kDegPerHour;
  else if (term == "beta4") value = parse_quantity(v, dim::kAcceleration, field, "5e-6 g") / unit::kStandardGravity;
  else if (term == "beta2" || term == "beta3") value = parse_quantity(v, dim::kNone, field, "1e-6");
  else throw InputError(field, "unknown term \"" + excerpt(term) + "\"; allowed: beta1, beta2, beta3, beta4");
  if (!(value > 0.0)) throw InputError(field, "the target must be positive, got \"" + excerpt(v) + "\"");
  return {term, value};
}

CaltimePlan load_caltime_plan(const std::string& path, const std::string& field) {
  const nlohmann::json j = read_json_file(path, field);
  const JsonObject root(j, path);
  root.allow_only({"schema", "name", "comment", "positions"});
  if (root.has("schema") && root.get_string("schema") != "isu.caltime-plan/1")
    throw InputError(root.path("schema"), "unknown schema; allowed: isu.caltime-plan/1");
  CaltimePlan plan;
  plan.name = root.has("name") ? root.get_string("name") : path;
  const auto& arr = root.raw("positions");
  if (!arr.is_array() || arr.empty()) throw InputError(root.path("positions"), "expected a non-empty array of positions");
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const JsonObject o(arr[i], root.path("positions[" + std::to_string(i) + "]"));
    o.allow_only({"name", "sensor", "axis", "bubble", "target", "count", "comment"});
    CaltimePlanPosition p;
    p.name = o.has("name") ? o.get_string("name") : "position " + std::to_string(i + 1);
    const std::string sensor = o.get_string("sensor");
    p.sensor = parse_sensor(sensor, o.path("sensor"));
    p.axis = parse_axis(o.get_string("axis"), o.path("axis"));
    p.bubble = o.has("bubble") ? parse_bubble(o.get_string("bubble"), o.path("bubble")) : BubbleModel::kNone;
    std::tie(p.term, p.target) = parse_target(o.get_string("target"), o.path("target"));
    const bool gyro_term = p.term == "beta1" || p.term == "beta2";
    if (gyro_term != (p.sensor == Sensor::kGyro))
      throw InputError(o.path("target"), p.term + " is a coefficient of the " + (gyro_term ? "gyro" : "accelerometer") +
                                             "; allowed for a " + sensor + ": " + (gyro_term ? "beta3, beta4" : "beta1, beta2"));
    if (o.has("count")) {
      const double n = o.get_number("count");
      if (n < 1 || n != std::floor(n) || n > 1e6) throw InputError(o.path("count"), format_number(n) + "; allowed: a whole number of positions from 1 to 1e6");
      p.count = int(n);
    }
    plan.positions.push_back(p);
  }
  return plan;
}

void plan_time(const CaltimeConditions& c, const CaltimeSpectra& s, KernelChoice kernel, CaltimePlan& plan) {
  require_valid(c);
  plan.total_s = 0.0;
  for (auto& p : plan.positions) {
    p.result = shortest_dt(c, s, p.sensor, p.axis, p.bubble, kernel, p.term, p.target);
    plan.total_s += p.result.dt_s ? p.count * *p.result.dt_s : kInf;
  }
}

ContributionCoefficients contribution_coefficients(const CaltimeConditions& c, const CaltimeSpectra& s, Sensor sensor,
                                                   SensorAxis axis, BubbleModel bubble, KernelChoice kernel,
                                                   const std::string& source, double dt_lo, double dt_hi) {
  const auto terms = noise_terms(c, s, sensor, axis, bubble);
  const NoiseTerm* term = nullptr;
  for (const auto& t : terms)
    if (t.source == source) term = &t;
  if (!term) throw InputError("source", "no noise source \"" + excerpt(source) + "\" for this sensor and axis");
  const double bw = sensor_bandwidth(s, sensor);
  const double to_out = sensor == Sensor::kGyro ? unit::kDegPerHour : unit::kStandardGravity;
  Eigen::Matrix4d A;
  Eigen::Vector4d y;
  for (int i = 0; i < 4; ++i) {
    const double dt = dt_lo * std::pow(dt_hi / dt_lo, i / 3.0);
    A.row(i) << 1.0, 1.0 / dt, 1.0 / (dt * dt), dt;
    y[i] = variance(term->spectrum, dt, kernel, bw, c.report_level) / (to_out * to_out);
  }
  const Eigen::Vector4d x = A.colPivHouseholderQr().solve(y);
  return {x[0], x[1], x[2], x[3]};
}

TargetResult shortest_dt(const CaltimeConditions& c, const CaltimeSpectra& s, Sensor sensor, SensorAxis axis,
                         BubbleModel bubble, KernelChoice kernel, const std::string& term, double target) {
  require_valid(c);
  TargetResult r{term, target, {}, {}, {}};
  term_value(CoefficientErrors{}, term);  // validates the name
  if (!(target > 0.0)) throw InputError("target", std::to_string(target) + " is not allowed; allowed: a target above 0");
  const bool gyro_term = term == "beta1" || term == "beta2";
  if (gyro_term != (sensor == Sensor::kGyro)) return r;  // the term belongs to the other sensor
  // Quantization: beta = k / dt exactly.
  r.dt_quantization_s = term_value(quantization_errors(c, 1.0), term) / target;
  // Noise: scan a log grid from 1 s to 1e7 s for the first dt that meets the target, then refine.
  const auto f = [&](double log_dt) {
    return std::log(term_value(noise_errors(c, s, sensor, axis, bubble, kernel, std::exp(log_dt)), term) / target);
  };
  double prev = std::log(1.0), fprev = f(prev);
  if (fprev <= 0.0) r.dt_noise_s = 1.0;
  for (int i = 1; i <= 140 && !r.dt_noise_s; ++i) {
    const double x = std::log(1.0) + i * std::log(1e7) / 140.0, fx = f(x);
    if (fx <= 0.0) {
      boost::uintmax_t iters = 60;
      const auto root = boost::math::tools::toms748_solve(f, prev, x, fprev, fx,
                                                          boost::math::tools::eps_tolerance<double>(40), iters);
      r.dt_noise_s = std::exp(0.5 * (root.first + root.second));
    }
    prev = x;
    fprev = fx;
  }
  if (r.dt_noise_s && r.dt_quantization_s) r.dt_s = std::max(*r.dt_noise_s, *r.dt_quantization_s);
  return r;
}

}  // namespace isu
