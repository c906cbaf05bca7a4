#include "imu_log/static_intervals.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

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
  auto fail = [&](const std::string& field, double v, const char* allowed) {
    if (why) *why = "StaticOptions." + field + ": " + format_number(v) + "; allowed: " + allowed;
    return false;
  };
  for (const auto& [name, v] : {std::pair<const char*, double>{"window_s", window_s}, {"initial_static_s", initial_static_s},
                                {"min_interval_s", min_interval_s}})
    if (!(v > 0.0) || !std::isfinite(v) || v > 1e6) return fail(name, v, "above 0 s, at most 1e6 s");
  if (window_s > initial_static_s) return fail("window_s", window_s, "at most initial_static_s (the window must fit in the initial rest)");
  if (threshold_multiple && (!(*threshold_multiple > 0.0) || *threshold_multiple > 1e6))
    return fail("threshold_multiple", *threshold_multiple, "above 0, at most 1e6");
  return true;
}

std::vector<double> moving_variance_norm(const Eigen::Matrix<double, Eigen::Dynamic, 3>& x, std::size_t w) {
  const std::size_t n = std::size_t(x.rows());
  std::vector<double> out(n, 0.0);
  if (n == 0) return out;
  w = std::max<std::size_t>(3, std::min(w | 1, n - (n % 2 == 0 ? 1 : 0)));
  const Eigen::RowVector3d centre = x.colwise().mean();  // running sums about the mean: no cancellation
  std::vector<Eigen::Vector3d> s1(n + 1, Eigen::Vector3d::Zero()), s2(n + 1, Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d v = (x.row(Eigen::Index(i)) - centre).transpose();
    s1[i + 1] = s1[i] + v;
    s2[i + 1] = s2[i] + v.cwiseProduct(v);
  }
  const std::size_t h = w / 2;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t b = std::min(i > h ? i - h : 0, n - w), e = b + w;
    const Eigen::Vector3d m = (s1[e] - s1[b]) / double(w);
    const Eigen::Vector3d var = ((s2[e] - s2[b]) / double(w) - m.cwiseProduct(m)).cwiseMax(0.0) * (double(w) / double(w - 1));
    out[i] = var.norm();
  }
  return out;
}

StaticDetection detect_static_intervals(const ImuLog& log, const StaticOptions& o, double k) {
  if (std::string why; !o.IsValid(&why)) throw InputError("", why);
  StaticDetection d;
  d.multiple = k;
  const double ts = log.sample_time_s();
  const std::size_t n = log.size();
  d.window_samples = std::max<std::size_t>(3, std::size_t(std::lround(o.window_s / ts)) | 1);
  const std::size_t init_end = std::size_t(std::upper_bound(log.t_s.begin(), log.t_s.end(), log.t_s[0] + o.initial_static_s) - log.t_s.begin());
  if (init_end < d.window_samples || init_end >= n)
    throw InputError("initial static interval", seconds(o.initial_static_s) + " against a log of " + seconds(log.t_s.back() - log.t_s[0]) +
                                                    "; allowed: a log that begins at rest for T_init (at least one window, " +
                                                    seconds(o.window_s) + ") and moves after");
  const std::vector<double> sa = moving_variance_norm(log.accel, d.window_samples);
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
