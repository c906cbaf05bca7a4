#include "imu_log/allan_analysis.h"

#include <algorithm>
#include <cmath>

#include "models/datasheet_noise.h"
#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/units.h"
#include "models/version.h"

namespace isu {
namespace {

const std::vector<std::string> kChannels = {"gx", "gy", "gz", "ax", "ay", "az"};

DatasheetNoise noise_of(const AllanFit& f, double tau0) {
  DatasheetNoise n;
  n.quantization = f.terms[0].value;
  n.sample_time_s = n.quantization > 0.0 ? tau0 : 0.0;
  n.random_walk = f.terms[1].value;
  n.bias_instability = f.terms[2].value;
  n.rate_random_walk = f.terms[3].value;
  return n;
}

}  // namespace

RawToPhysical raw_to_physical_from_calibration(const std::string& path, const std::string& field) {
  const nlohmann::json j = read_json_file(path, field);
  const JsonObject root(j, path);
  if (!root.has("triads"))
    throw InputError(path, "no \"triads\" block; allowed: the isu.calibration/1 of isu calibrate --log (its triads turn counts into units)");
  const JsonObject t = root.child("triads");
  RawToPhysical r;
  r.source = path;
  for (const char* kind : {"gyro", "accelerometer"}) {
    const JsonObject k = t.child(kind);
    const bool gyro = std::string(kind) == "gyro";
    (gyro ? r.gyro_matrix : r.accel_matrix) = k.get_matrix3("matrix");
    (gyro ? r.gyro_bias : r.accel_bias) = k.get_vector3("bias");
  }
  return r;
}

AllanAnalysis analyse_allan(const ImuLog& log, const std::vector<std::string>& wanted, const std::optional<RawToPhysical>& cal,
                            std::optional<double> start_s, std::optional<double> end_s) {
  AllanAnalysis a;
  a.source = log.source;
  a.tau0_s = log.sample_time_s();
  const double t0 = start_s.value_or(log.t_s.front()), t1 = end_s.value_or(log.t_s.back());
  const auto b = std::size_t(std::lower_bound(log.t_s.begin(), log.t_s.end(), t0) - log.t_s.begin());
  const auto e = std::size_t(std::upper_bound(log.t_s.begin(), log.t_s.end(), t1) - log.t_s.begin());
  if (!(t1 > t0) || e <= b + 8)
    throw InputError("--start/--end", format_number(t0) + " s to " + format_number(t1) + " s holds " + std::to_string(e > b ? e - b : 0) +
                                          " samples; allowed: a part of the log with at least 9");
  a.duration_s = log.t_s[e - 1] - log.t_s[b];
  const std::vector<std::string> names = wanted.empty() ? kChannels : wanted;
  for (const auto& n : names)
    if (std::find(kChannels.begin(), kChannels.end(), n) == kChannels.end())
      throw InputError("--channels", "\"" + excerpt(n) + "\"; allowed: gx, gy, gz, ax, ay, az");
  Eigen::Matrix<double, Eigen::Dynamic, 3> g = log.gyro.middleRows(Eigen::Index(b), Eigen::Index(e - b));
  Eigen::Matrix<double, Eigen::Dynamic, 3> ac = log.accel.middleRows(Eigen::Index(b), Eigen::Index(e - b));
  std::string gu = log.gyro_unit, au = log.accel_unit;
  a.physical = !log.gyro_counts && !log.accel_counts;
  if (cal) {
    if (log.gyro_counts) {
      g = ((g.rowwise() - cal->gyro_bias.transpose()) * cal->gyro_matrix.transpose()).eval();
      gu = "rad/s";
    }
    if (log.accel_counts) {
      ac = ((ac.rowwise() - cal->accel_bias.transpose()) * cal->accel_matrix.transpose()).eval();
      au = "m/s^2";
    }
    a.physical = true;
  }
  for (const auto& n : names) {
    ChannelAllan c;
    c.name = n;
    c.gyro = n[0] == 'g';
    c.unit = c.gyro ? gu : au;
    const int axis = n[1] - 'x';
    const Eigen::VectorXd y = (c.gyro ? g : ac).col(axis);
    c.points = overlapping_allan(y, a.tau0_s);
    c.fit = fit_allan_terms(c.points);
    a.channels.push_back(c);
  }
  return a;
}

nlohmann::json allan_to_json(const AllanAnalysis& a) {
  nlohmann::json j;
  j["schema"] = "isu.allan/1";
  j["isu_version"] = isu_version();
  j["source"] = a.source;
  j["sample_time_s"] = a.tau0_s;
  j["duration_s"] = a.duration_s;
  j["conventions"] = {{"deviation", "overlapping Allan deviation of the rate, octave-spaced tau"},
                      {"interval", "68.3 % chi-square interval, edf of white rate noise (Howe, Allan and Barnes)"},
                      {"fit", "sigma^2 = 3 Q^2/tau^2 + N^2/tau + (2 ln 2/pi) B^2 + K^2 tau/3 + R^2 tau^2/2, weighted non-negative least squares"}};
  nlohmann::json chans = nlohmann::json::array();
  for (const auto& c : a.channels) {
    nlohmann::json pts = nlohmann::json::array();
    for (const auto& p : c.points)
      pts.push_back({{"tau_s", p.tau_s}, {"deviation", p.deviation}, {"low", p.low}, {"high", p.high}, {"edf", p.edf}});
    nlohmann::json terms = nlohmann::json::object();
    const char* units[5] = {" s", " sqrt(s)", "", " /sqrt(s)", " /s"};
    for (std::size_t k = 0; k < c.fit.terms.size(); ++k) {
      const auto& t = c.fit.terms[k];
      terms[t.name] = {{"value", t.value}, {"one_sigma", t.one_sigma}, {"fitted", t.fitted}, {"unit", c.unit + units[k]}};
    }
    chans.push_back({{"channel", c.name}, {"unit", c.unit}, {"points", pts}, {"terms", terms}, {"chi2", c.fit.chi2}, {"dof", c.fit.dof}});
  }
  j["channels"] = chans;
  return j;
}

InstrumentSpec allan_noise_spec(const AllanAnalysis& a) {
  if (!a.physical)
    throw InputError("--spec-out", "the log is in counts: the Allan terms have no units for a spec; allowed: with --calibration CAL.json "
                                   "(isu calibrate --log --out CAL.json), or a log in units");
  const nlohmann::json empty = {{"schema", "isu.instrument/1"},
                                {"name", "noise from the Allan deviation of " + a.source},
                                {"gyro", nlohmann::json::object()},
                                {"accelerometer", nlohmann::json::object()}};
  InstrumentSpec s = parse_instrument_spec(empty, "allan");
  for (const auto& c : a.channels) {
    const int k = (c.gyro ? 0 : 3) + (c.name[1] - 'x');
    s.noise[std::size_t(k)] = noise_of(c.fit, a.tau0_s);
  }
  return s;
}

nlohmann::json allan_spectra_json(const AllanAnalysis& a) {
  if (!a.physical) throw InputError("--spectra-out", "the log is in counts: no units for a spectra file; allowed: with --calibration CAL.json");
  nlohmann::json j = {{"schema", "isu.spectra/1"},
                      {"comment", "The instruments' noise from the Allan deviation of " + a.source +
                                      ": each kind's terms the root mean square over its channels. The laboratory's spectra stay the source's."}};
  for (const bool gyro : {true, false}) {
    std::vector<double> sums(4, 0.0);
    int count = 0;
    for (const auto& c : a.channels) {
      if (c.gyro != gyro) continue;
      const DatasheetNoise n = noise_of(c.fit, a.tau0_s);
      sums[0] += n.random_walk * n.random_walk;
      sums[1] += n.bias_instability * n.bias_instability;
      sums[2] += n.rate_random_walk * n.rate_random_walk;
      sums[3] += n.quantization * n.quantization;
      ++count;
    }
    if (!count) continue;
    DatasheetNoise n;
    n.random_walk = std::sqrt(sums[0] / count);
    n.bias_instability = std::sqrt(sums[1] / count);
    n.rate_random_walk = std::sqrt(sums[2] / count);
    n.quantization = std::sqrt(sums[3] / count);
    n.sample_time_s = n.quantization > 0.0 ? a.tau0_s : 0.0;
    j[gyro ? "gyro_noise" : "accelerometer_noise"] = {{"datasheet", datasheet_noise_to_json(n, gyro)}};
  }
  return j;
}

}  // namespace isu
