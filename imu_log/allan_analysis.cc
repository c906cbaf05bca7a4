#include "imu_log/allan_analysis.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <thread>
#include <nlohmann/json.hpp>

#include "imu_log/static_intervals.h"
#include "models/datasheet_noise.h"
#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/units.h"
#include "models/version.h"

namespace isu {
namespace {

const std::vector<std::string> kChannels = {"gx", "gy", "gz", "ax", "ay", "az"};

// The resolved terms as datasheet noise (a term the log does not resolve is left out: a bias
// instability from 50 s of data is no measurement).
DatasheetNoise noise_of(const AllanFit& f, double tau0) {
  auto v = [&](int k) { return f.terms[std::size_t(k)].resolved ? f.terms[std::size_t(k)].value : 0.0; };
  DatasheetNoise n;
  n.quantization = v(0);
  n.sample_time_s = n.quantization > 0.0 ? tau0 : 0.0;
  n.random_walk = v(1);
  n.bias_instability = v(2);
  n.rate_random_walk = v(3);
  return n;
}

}  // namespace

RawToPhysical raw_to_physical_from_calibration(const std::string& path, const std::string& field) {
  return raw_to_physical_from_json(read_json_file(path, field), path);
}

RawToPhysical raw_to_physical_from_json(const nlohmann::json& j, const std::string& path) {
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
    if (k.has("frame")) r.frame = k.get_string("frame");
  }
  if (root.has("log")) {
    const JsonObject l = root.child("log");
    if (l.has("gyro_unit")) r.gyro_raw_unit = l.get_string("gyro_unit");
    if (l.has("accelerometer_unit")) r.accel_raw_unit = l.get_string("accelerometer_unit");
  }
  return r;
}

std::vector<std::pair<double, double>> moving_spans(const ImuLog& log, std::size_t b, std::size_t e) {
  std::vector<std::pair<double, double>> spans;
  if (e <= b + 8) return spans;
  const double tau0 = log.sample_time_s();
  const std::size_t n = e - b;
  const std::size_t w = std::min(static_window_samples(tau0, 2.0), std::max<std::size_t>(3, (n / 10) | 1));
  std::vector<bool> moving(n, false);
  for (const bool gyro : {false, true}) {
    const Eigen::Matrix<double, Eigen::Dynamic, 3> x = (gyro ? log.gyro : log.accel).middleRows(Eigen::Index(b), Eigen::Index(n));
    const std::vector<double> v = moving_variance_norm(x, w);
    std::vector<double> sorted = v;
    std::nth_element(sorted.begin(), sorted.begin() + long(n / 2), sorted.end());
    const double median = sorted[n / 2];
    if (!(median > 0.0)) continue;
    for (std::size_t i = 0; i < n; ++i) moving[i] = moving[i] || v[i] > 10.0 * median;
  }
  for (std::size_t i = 0; i < n;) {
    if (!moving[i]) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < n && moving[j]) ++j;
    const double t0 = log.t_s[b + i], t1 = log.t_s[b + j - 1];
    if (!spans.empty() && t0 - spans.back().second < double(w) * tau0) spans.back().second = t1;
    else spans.push_back({t0, t1});
    i = j;
  }
  return spans;
}

bool AllanOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(confidence > 0.0 && confidence < 1.0))
    return fail("AllanOptions.confidence: " + format_number(confidence) + "; allowed: above 0 and below 1 (0.683 is one sigma, 0.95)");
  if (deviations.empty()) return fail("AllanOptions.deviations: none; allowed: one or more of oadev, mdev, ohdev, totdev");
  return true;
}

AllanAnalysis analyse_allan(const ImuLog& log, const std::vector<std::string>& wanted, const std::optional<RawToPhysical>& cal,
                            std::optional<double> start_s, std::optional<double> end_s, const AllanOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw InputError("", why);
  AllanAnalysis a;
  a.options = options;
  a.source = log.source;
  a.tau0_s = log.sample_time_s();
  const double t0 = start_s.value_or(log.t_s.front()), t1 = end_s.value_or(log.t_s.back());
  const auto b = std::size_t(std::lower_bound(log.t_s.begin(), log.t_s.end(), t0) - log.t_s.begin());
  const auto e = std::size_t(std::upper_bound(log.t_s.begin(), log.t_s.end(), t1) - log.t_s.begin());
  if (!(t1 > t0) || e <= b + 8)
    throw InputError("--start/--end", format_number(t0) + " s to " + format_number(t1) + " s holds " + std::to_string(e > b ? e - b : 0) +
                                          " samples; allowed: a part of the log with at least 9");
  a.duration_s = log.t_s[e - 1] - log.t_s[b];
  if (options.refuse_motion) {
    const auto spans = moving_spans(log, b, e);
    if (!spans.empty()) {
      // The longest still part between the moving spans: what --start/--end could take.
      double best0 = log.t_s[b], best1 = spans.front().first, edge = spans.front().second;
      for (std::size_t k = 1; k <= spans.size(); ++k) {
        const double next = k < spans.size() ? spans[k].first : log.t_s[e - 1];
        if (next - edge > best1 - best0) best0 = edge, best1 = next;
        if (k < spans.size()) edge = spans[k].second;
      }
      std::string list;
      for (std::size_t k = 0; k < spans.size() && k < 4; ++k)
        list += (k ? ", " : "") + format_number(spans[k].first, 4) + " s to " + format_number(spans[k].second, 4) + " s";
      if (spans.size() > 4) list += " and " + std::to_string(spans.size() - 4) + " more";
      throw InputError("--start/--end", excerpt(log.source) + " moves from " + list + " (its moving variance above ten times its median): the "
                                        "Allan deviation of a moving log is not the instrument's noise; allowed: a still part, e.g. --start " +
                                        format_number(best0, 6) + " --end " + format_number(best1, 6) + " (its longest), or --allow-motion");
    }
  }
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
  // Every channel is checked first (a stuck one is bad input, named), then analysed on as many
  // threads as the machine has: the channels are independent.
  for (const auto& n : names) {
    const Eigen::VectorXd y = (n[0] == 'g' ? g : ac).col(n[1] - 'x');
    // A channel that never changes (stuck, disconnected, saturated) has no Allan deviation to fit:
    // bad input, named, not a non-finite fit.
    if (y.size() > 0 && (y.array() == y[0]).all())
      throw InputError("--channels", "channel " + n + " reads " + format_number(y[0]) + " in every sample of " + excerpt(log.source) +
                                         " (stuck or disconnected); allowed: channels that vary (leave it out with --channels)");
  }
  a.channels.resize(names.size());
  auto analyse = [&](std::size_t k) {
    ChannelAllan& c = a.channels[k];
    c.name = names[k];
    c.gyro = c.name[0] == 'g';
    c.unit = c.gyro ? gu : au;
    const Eigen::VectorXd y = (c.gyro ? g : ac).col(c.name[1] - 'x');
    c.points = overlapping_allan(y, a.tau0_s, options.confidence);
    c.fit = fit_allan_terms(c.points);
    for (const Deviation d : options.deviations)
      c.deviations.push_back({d, d == Deviation::kOverlappingAllan && options.taus == TauSet::kOctave
                                     ? c.points
                                     : allan_deviation(y, a.tau0_s, d, options.taus, options.confidence)});
  };
  const std::size_t threads = std::min<std::size_t>(names.size(), std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::exception_ptr> errors(threads);
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t)
    pool.emplace_back([&, t] {
      try {
        for (std::size_t k = t; k < names.size(); k += threads) analyse(k);
      } catch (...) {
        errors[t] = std::current_exception();
      }
    });
  try {
    for (std::size_t k = 0; k < names.size(); k += threads) analyse(k);
  } catch (...) {
    errors[0] = std::current_exception();
  }
  for (auto& th : pool) th.join();
  for (const auto& error : errors)
    if (error) std::rethrow_exception(error);
  return a;
}

nlohmann::json allan_to_json(const AllanAnalysis& a) {
  nlohmann::json j;
  j["schema"] = "isu.allan/1";
  j["isu_version"] = isu_version();
  j["source"] = a.source;
  j["sample_time_s"] = a.tau0_s;
  j["duration_s"] = a.duration_s;
  j["conventions"] = {{"deviation", "points: the overlapping Allan deviation of the rate at octave tau (the fit's); deviations: each asked "
                                    "for (oadev, mdev, ohdev, totdev, NIST SP 1065) at the tau set " + std::string(tau_set_name(a.options.taus))},
                      {"interval", format_number(100.0 * a.options.confidence, 4) + " % chi-square interval with Greenhall's edf for the noise "
                                   "type identified at each tau (lag-1 autocorrelation, R(n), B1; alpha: S_y ~ f^alpha); the exact "
                                   "discrete edf for white phase, white rate and random-walk rate up to m = 256"},
                      {"fit", "sigma^2 = 3 Q^2/tau^2 + N^2/tau + (2 ln 2/pi) B^2 + K^2 tau/3 + R^2 tau^2/2, weighted non-negative least squares"}};
  nlohmann::json chans = nlohmann::json::array();
  for (const auto& c : a.channels) {
    auto points_json = [](const std::vector<AllanPoint>& list) {
      nlohmann::json pts = nlohmann::json::array();
      for (const auto& p : list)
        pts.push_back({{"tau_s", p.tau_s}, {"m", p.m}, {"deviation", p.deviation}, {"low", p.low}, {"high", p.high}, {"edf", p.edf},
                       {"alpha", p.alpha}, {"noise_identified_by", p.noise_method}});
      return pts;
    };
    const nlohmann::json pts = points_json(c.points);
    nlohmann::json devs = nlohmann::json::object();
    for (const auto& [d, list] : c.deviations) devs[deviation_name(d)] = points_json(list);
    nlohmann::json terms = nlohmann::json::object();
    const char* units[5] = {" s", " sqrt(s)", "", " /sqrt(s)", " /s"};
    for (std::size_t k = 0; k < c.fit.terms.size(); ++k) {
      const auto& t = c.fit.terms[k];
      terms[t.name] = {{"value", t.value}, {"one_sigma", t.one_sigma}, {"fitted", t.fitted}, {"resolved", t.resolved}, {"unit", c.unit + units[k]}};
      if (!t.note.empty()) terms[t.name]["note"] = t.note;
    }
    chans.push_back({{"channel", c.name}, {"unit", c.unit}, {"points", pts}, {"deviations", devs}, {"terms", terms}, {"chi2", c.fit.chi2},
                     {"dof", c.fit.dof}});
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

std::string allan_kalibr_yaml(const AllanAnalysis& a) {
  if (!a.physical) throw InputError("--yaml-out", "the log is in counts: no units for an imu.yaml; allowed: with --calibration CAL.json");
  std::string out = "# The noise of " + a.source + " from its Allan deviation (isu allan): continuous-time densities, SI.\n";
  for (const bool gyro : {true, false}) {
    // Random walk (term 1) and rate random walk (term 3): the rms over the kind's channels.
    double s[2] = {0.0, 0.0};
    int count = 0;
    std::string notes[2];
    for (const auto& c : a.channels) {
      if (c.gyro != gyro) continue;
      ++count;
      for (int w = 0; w < 2; ++w) {
        const AllanTerm& t = c.fit.terms[std::size_t(w == 0 ? 1 : 3)];
        s[w] += t.value * t.value;
        if (t.fitted && !t.resolved) notes[w] += (notes[w].empty() ? "" : "; ") + c.name + " " + t.note;
        if (!t.fitted) notes[w] += (notes[w].empty() ? "" : "; ") + c.name + " not in the fit";
      }
    }
    if (!count) continue;
    const char* kind = gyro ? "gyroscope" : "accelerometer";
    const std::string keys[2] = {std::string(kind) + "_noise_density", std::string(kind) + "_random_walk"};
    for (int w = 0; w < 2; ++w) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.6e", std::sqrt(s[w] / count));
      out += keys[w] + ": " + buf + (notes[w].empty() ? "" : "  # " + notes[w]) + "\n";
    }
  }
  char rate[64];
  std::snprintf(rate, sizeof rate, "%.10g", 1.0 / a.tau0_s);
  out += std::string("update_rate: ") + rate + "\n";
  return out;
}

}  // namespace isu
