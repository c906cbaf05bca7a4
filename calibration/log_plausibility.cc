#include "calibration/log_plausibility.h"

#include <algorithm>
#include <cmath>

#include "models/input_error.h"
#include "models/units.h"

namespace isu {

void check_log_plausible(const ImuLog& log, double g) {
  if (log.size() < 2) return;
  const double span = log.t_s.back() - log.t_s.front();
  const double head = std::min(2.0, 0.1 * span);
  const std::size_t n = std::max<std::size_t>(
      1, std::size_t(std::upper_bound(log.t_s.begin(), log.t_s.end(), log.t_s.front() + head) - log.t_s.begin()));
  const Eigen::Vector3d gyro = log.gyro.topRows(Eigen::Index(n)).colwise().mean().transpose();
  const Eigen::Vector3d accel = log.accel.topRows(Eigen::Index(n)).colwise().mean().transpose();
  const std::string where = "(the mean of the log's first " + format_number(head, 2) + " s, its initial rest)";
  const bool swapped = !log.gyro_counts && !log.accel_counts && accel.norm() < 0.2 * g && gyro.norm() > 0.5 * g && gyro.norm() < 2.0 * g;
  if (swapped)
    throw InputError("--log-gyro", "the gyros read " + format_number(gyro.norm(), 3) + " rad/s and the accelerometers " +
                                       format_number(accel.norm(), 3) + " m/s^2 at rest " + where +
                                       "; allowed: the gyros' log as --log-gyro and the accelerometers' as --log-accel (they look swapped)");
  if (!log.gyro_counts && gyro.norm() > 10.0)
    throw InputError("--log-format", "the gyros read " + format_number(gyro.norm(), 3) + " rad/s at rest " + where +
                                         "; allowed: rates of a unit at rest (under 10 rad/s): these look like raw counts: pass "
                                         "--log-format gyro=rate:counts (or the unit they are in)");
  if (!log.accel_counts && (accel.norm() > 2.0 * g || accel.norm() < 0.5 * g))
    throw InputError("--log-format", "the accelerometers read " + format_number(accel.norm(), 3) + " m/s^2 at rest " + where +
                                         ", against a gravity of " + format_number(g, 6) + " m/s^2; allowed: accelerations of about g in the " +
                                         "stated unit: " +
                                         (accel.norm() > 100.0 * g ? std::string("these look like raw counts: pass --log-format accelerometer=acceleration:counts")
                                                                   : std::string("check the unit (accelerometer=acceleration:g, or :m/s^2) and --gravity")));
}

void check_triads_not_swapped(const StaticDetection& d) {
  if (d.intervals.size() < 3) return;
  // Each triad's spread of interval means (the largest channel's range) over its typical per-sample scatter.
  const auto spread = [&](bool accel) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    std::vector<double> sd;
    for (const auto& v : d.intervals) {
      const Eigen::Vector3d& m = accel ? v.accel_mean : v.gyro_mean;
      lo = lo.cwiseMin(m);
      hi = hi.cwiseMax(m);
      sd.push_back(std::sqrt((accel ? v.accel_variance : v.gyro_variance).sum() / 3.0));
    }
    std::nth_element(sd.begin(), sd.begin() + std::ptrdiff_t(sd.size() / 2), sd.end());
    const double scatter = std::max(sd[sd.size() / 2], 1e-300);
    return (hi - lo).maxCoeff() / scatter;
  };
  const double a = spread(true), g = spread(false);
  if (g > a)
    throw InputError("--log-gyro", "between the static positions the gyro channels move " + format_number(g, 3) +
                                       " times their noise and the accelerometer channels only " + format_number(a, 3) +
                                       "; allowed: the gyros' log as --log-gyro and the accelerometers' as --log-accel, or their columns in "
                                       "that order (they look swapped)");
}

}  // namespace isu
