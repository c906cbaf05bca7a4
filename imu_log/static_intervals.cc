#include "imu_log/static_intervals.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "models/input_error.h"
#include "models/units.h"

namespace isu {
namespace {

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g s", s);
  return buf;
}

// Mean and per-sample variance of each channel over [b, e).
void moments(const Eigen::Matrix<double, Eigen::Dynamic, 3>& x, std::size_t b, std::size_t e, Eigen::Vector3d& mean, Eigen::Vector3d& var) {
  const auto block = x.middleRows(Eigen::Index(b), Eigen::Index(e - b));
  mean = block.colwise().mean().transpose();
  const double n = double(e - b);
  var = ((block.rowwise() - mean.transpose()).array().square().colwise().sum() / std::max(1.0, n - 1.0)).transpose();
}

}  // namespace

bool StaticOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& field, double v, const std::string& allowed) {
    if (why) *why = "StaticOptions." + field + ": " + format_number(v) + "; allowed: " + allowed;
    return false;
  };
  for (const auto& [name, v] : {std::pair<const char*, double>{"window_s", window_s}, {"initial_static_s", initial_static_s},
                                {"min_interval_s", min_interval_s}})
    if (!(v > 0.0) || !std::isfinite(v) || v > 1e6) return fail(name, v, "above 0 s, at most 1e6 s");
  if (window_s > initial_static_s) return fail("window_s", window_s, "at most the initial rest, " + format_number(initial_static_s) + " s (the window must fit in it)");
  if (threshold_multiple && (!(*threshold_multiple > 0.0) || *threshold_multiple > 1e6))
    return fail("threshold_multiple", *threshold_multiple, "above 0, at most 1e6");
  return true;
}

std::vector<double> moving_variance_norm(const Eigen::Matrix<double, Eigen::Dynamic, 3>& x, std::size_t w) {
  const std::size_t n = std::size_t(x.rows());
  std::vector<double> out(n, 0.0);
  if (n < 2) return out;  // no variance from one sample
  // The window fits in the signal: odd, 3 or more, at most n; a signal of two samples is its own window.
  w = n == 2 ? 2 : std::max<std::size_t>(3, std::min(w | 1, n - (n % 2 == 0 ? 1 : 0)));
  // Sums over a window that slides one sample at a time, about the signal's mean (no cancellation);
  // re-summed from scratch every 4096 steps so that rounding does not accumulate.
  const Eigen::RowVector3d centre = x.colwise().mean();
  const std::size_t h = w / 2;
  Eigen::Vector3d s1 = Eigen::Vector3d::Zero(), s2 = Eigen::Vector3d::Zero();
  std::size_t b = std::numeric_limits<std::size_t>::max();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t nb = std::min(i > h ? i - h : 0, n - w);
    if (b == std::numeric_limits<std::size_t>::max() || (nb != b && nb % 4096 == 0)) {
      s1.setZero();
      s2.setZero();
      for (std::size_t j = nb; j < nb + w; ++j) {
        const Eigen::Vector3d v = (x.row(Eigen::Index(j)) - centre).transpose();
        s1 += v;
        s2 += v.cwiseProduct(v);
      }
      b = nb;
    }
    while (b < nb) {
      const Eigen::Vector3d out_v = (x.row(Eigen::Index(b)) - centre).transpose(), in_v = (x.row(Eigen::Index(b + w)) - centre).transpose();
      s1 += in_v - out_v;
      s2 += in_v.cwiseProduct(in_v) - out_v.cwiseProduct(out_v);
      ++b;
    }
    const Eigen::Vector3d m = s1 / double(w);
    const Eigen::Vector3d var = (s2 / double(w) - m.cwiseProduct(m)).cwiseMax(0.0) * (double(w) / double(w - 1));
    out[i] = var.norm();
  }
  return out;
}

double find_initial_rest_s(const ImuLog& log, double window_s) {
  const std::size_t n = log.size();
  const double ts = log.sample_time_s();
  const std::size_t w = std::max<std::size_t>(3, std::size_t(std::lround(window_s / ts)) | 1);
  const double t0 = log.t_s.front(), span = log.t_s.back() - t0;
  if (n < 4 * w)
    throw InputError("initial static interval", "a log of " + seconds(span) + " is too short to find its initial rest with a " +
                                                    seconds(window_s) + " window; allowed: a log that begins at rest for a few seconds");
  const std::vector<double> sa = moving_variance_norm(log.accel, w);
  const double head = std::min(5.0, 0.2 * span);
  const std::size_t head_end = std::max<std::size_t>(w, std::size_t(std::upper_bound(log.t_s.begin(), log.t_s.end(), t0 + head) - log.t_s.begin()));
  std::vector<double> first(sa.begin(), sa.begin() + std::ptrdiff_t(std::min(head_end, n)));
  std::nth_element(first.begin(), first.begin() + std::ptrdiff_t(first.size() / 2), first.end());
  const double reference = first[first.size() / 2];
  std::size_t i = 0;
  while (i < n && sa[i] <= 10.0 * reference) ++i;
  if (i == n)
    throw InputError("initial static interval", "the log never moves (its moving variance stays within 10 times that of its first " +
                                                    seconds(head) + "); allowed: a log that begins at rest and then is turned");
  const double rest = log.t_s[i] - t0 - 0.5 * double(w) * ts;
  if (rest < 2.0 * window_s)
    throw InputError("initial static interval", "the log moves " + seconds(std::max(0.0, rest)) +
                                                    " after it begins; allowed: a log that begins at rest for at least two windows (" +
                                                    seconds(2.0 * window_s) + "), or give --initial-static");
  return rest;
}

std::size_t static_window_samples(double sample_time_s, double window_s) {
  return std::max<std::size_t>(3, std::size_t(std::lround(window_s / sample_time_s)) | 1);
}

StaticDetection detect_static_intervals(const ImuLog& log, const StaticOptions& o, double k) {
  if (std::string why; !o.IsValid(&why)) throw InputError("", why);
  const double ts = log.sample_time_s();
  return detect_static_intervals(log, o, k, ts, moving_variance_norm(log.accel, static_window_samples(ts, o.window_s)));
}

StaticDetection detect_static_intervals(const ImuLog& log, const StaticOptions& o, double k, double ts, const std::vector<double>& sa) {
  if (std::string why; !o.IsValid(&why)) throw InputError("", why);
  StaticDetection d;
  d.multiple = k;
  const std::size_t n = log.size();
  d.window_samples = static_window_samples(ts, o.window_s);
  if (sa.size() != n) throw InputError("", "detect_static_intervals: the moving variance has " + std::to_string(sa.size()) + " samples for a log of " + std::to_string(n));
  const std::size_t init_end = std::size_t(std::upper_bound(log.t_s.begin(), log.t_s.end(), log.t_s[0] + o.initial_static_s) - log.t_s.begin());
  if (init_end < d.window_samples || init_end >= n)
    throw InputError("initial static interval", seconds(o.initial_static_s) + " against a log of " + seconds(log.t_s.back() - log.t_s[0]) +
                                                    "; allowed: a log that begins at rest for T_init (at least one window, " +
                                                    seconds(o.window_s) + ") and moves after");
  // s_init: the variance norm of the initial rest taken as a whole (Tedaldi's reference).
  Eigen::Vector3d m, va, gyro_rest, vg;
  moments(log.accel, 0, init_end, m, va);
  moments(log.gyro, 0, init_end, gyro_rest, vg);
  d.initial_norm = va.norm();
  d.threshold = k * d.initial_norm;
  // A turn about the vertical at a steady rate leaves the accelerometers still: a run whose mean
  // gyro output departs from the rest's by more than 3 times the rest's per-sample scatter is turning.
  const double gyro_limit = 3.0 * std::sqrt(vg.sum());
  if (!(d.initial_norm > 0.0))
    throw InputError("initial static interval", "the accelerometers do not vary at all there (a constant signal); allowed: a recorded log");
  // The initial rest must itself be still by its own measure: its windows below the threshold.
  const double worst_init = *std::max_element(sa.begin(), sa.begin() + std::ptrdiff_t(init_end));
  if (worst_init > std::max(d.threshold, 3.0 * d.initial_norm))
    throw InputError("initial static interval", "the log moves within its first " + seconds(o.initial_static_s) +
                                                    " (moving variance " + format_number(worst_init / d.initial_norm, 3) +
                                                    " x the interval's own); allowed: a log that begins at rest (set a shorter T_init)");
  const double min_samples = o.min_interval_s / ts;
  // Candidate runs of still samples, with how far their mean gyro output departs from the rest's.
  struct Run {
    std::size_t begin, end;
    double turning;
  };
  std::vector<Run> runs;
  for (std::size_t i = 0; i < n;) {
    if (!(sa[i] < d.threshold)) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < n && sa[j] < d.threshold) ++j;
    Eigen::Vector3d gyro_mean, gyro_var;
    moments(log.gyro, i, j, gyro_mean, gyro_var);
    runs.push_back({i, j, (gyro_mean - gyro_rest).norm()});
    i = j;
  }
  // A steady turn stands out from the positions' own drifts: its departure is above both 3 times the
  // rest's per-sample scatter and 10 times the median departure of the runs long enough to keep.
  std::vector<double> departures;
  for (const auto& r : runs)
    if (double(r.end - r.begin) >= min_samples) departures.push_back(r.turning);
  double median = 0.0;
  if (!departures.empty()) {
    std::nth_element(departures.begin(), departures.begin() + std::ptrdiff_t(departures.size() / 2), departures.end());
    median = departures[departures.size() / 2];
  }
  const double turning_limit = std::max(gyro_limit, 10.0 * median);
  for (const auto& run_info : runs) {
    const std::size_t i = run_info.begin, j = run_info.end;
    RejectedRun run{i, j, log.t_s[i], log.t_s[j - 1], ""};
    const double dur = log.t_s[j - 1] - log.t_s[i];
    if (double(j - i) < min_samples) {
      run.reason = "too short (" + seconds(dur) + " < " + seconds(o.min_interval_s) + ")";
      d.rejected.push_back(run);
    } else if (run_info.turning > turning_limit && turning_limit > 0.0) {
      run.reason = "not still enough (its mean gyro output departs from the rest's by " +
                   format_number(run_info.turning / std::sqrt(vg.sum()), 3) +
                   " times the rest's per-sample scatter and " + format_number(median > 0 ? run_info.turning / median : 0.0, 3) +
                   " times the runs' median: a steady turn)";
      d.rejected.push_back(run);
    } else {
      StaticInterval s;
      s.begin = i;
      s.end = j;
      s.t_begin_s = log.t_s[i];
      s.t_end_s = log.t_s[j - 1];
      moments(log.accel, i, j, s.accel_mean, s.accel_variance);
      moments(log.gyro, i, j, s.gyro_mean, s.gyro_variance);
      d.intervals.push_back(s);
    }
  }
  if (d.intervals.empty() || d.intervals.front().begin > d.window_samples)
    throw InputError("initial static interval", "the log's initial rest was not found still at threshold " + format_number(k) +
                                                    " x its own moving variance; allowed: a log that begins at rest (a larger threshold or "
                                                    "a shorter T_init)");
  return d;
}

}  // namespace isu
