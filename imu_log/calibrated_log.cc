#include "imu_log/calibrated_log.h"

#include <charconv>

#include "models/input_error.h"

namespace isu {

ImuLog apply_calibration(const ImuLog& log, const RawToPhysical& cal, const std::string& field) {
  for (const auto& [kind, cal_unit, log_unit] : {std::tuple<const char*, std::string, std::string>{"gyro", cal.gyro_raw_unit, log.gyro_unit},
                                                 {"accelerometer", cal.accel_raw_unit, log.accel_unit}})
    if (!cal_unit.empty() && cal_unit != log_unit)
      throw InputError(field, std::string("its ") + kind + " triad was calibrated from a log in " + cal_unit + ", this log's " + kind +
                                  " channels are in " + log_unit + "; allowed: the log read with the --log-format of the calibration");
  ImuLog out = log;
  out.gyro = ((log.gyro.rowwise() - cal.gyro_bias.transpose()) * cal.gyro_matrix.transpose()).eval();
  out.accel = ((log.accel.rowwise() - cal.accel_bias.transpose()) * cal.accel_matrix.transpose()).eval();
  out.gyro_counts = out.accel_counts = false;
  out.gyro_unit = "rad/s";
  out.accel_unit = "m/s^2";
  return out;
}

std::string imu_log_text(const ImuLog& log, const std::vector<std::string>& comments) {
  std::string s;
  for (const auto& c : comments) s += "# " + c + "\n";
  s += "t gx gy gz ax ay az\n";
  s.reserve(s.size() + log.size() * 7 * 25);
  char buf[32];
  const auto put = [&](double v, char end) {
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
    s.append(buf, r.ptr);
    s.push_back(end);
  };
  for (std::size_t i = 0; i < log.size(); ++i) {
    put(log.t_s[i], ' ');
    for (int k = 0; k < 3; ++k) put(log.gyro(Eigen::Index(i), k), ' ');
    for (int k = 0; k < 3; ++k) put(log.accel(Eigen::Index(i), k), k == 2 ? '\n' : ' ');
  }
  return s;
}

}  // namespace isu
