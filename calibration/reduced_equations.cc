#include "calibration/reduced_equations.h"

#include <cmath>
#include <string>

#include "models/input_error.h"
#include "models/units.h"

namespace isu {
namespace {

// The position with body direction `axis_body` (+ or -) up, static or turning.
int find_position(const CalibrationReadings& r, const Vec3& axis_body, bool turning) {
  for (std::size_t i = 0; i < r.plan.positions.size(); ++i) {
    const auto& p = r.plan.positions[i];
    const Vec3 up = p.T_mount.transpose() * Vec3::UnitX();
    if ((p.rate_rad_s != 0.0) != turning) continue;
    if (turning && (p.rotary_axis_body - up).norm() > 1e-9) continue;  // turning about the vertical
    if ((up - axis_body).norm() < 1e-9) return int(i);
  }
  return -1;
}

}  // namespace

ReducedEstimates reduced_equation_estimates(const CalibrationReadings& r) {
  const Mounting m = source_mounting();
  for (int k = 0; k < 3; ++k) {
    const auto& g = r.instrument.mounting.gyro[std::size_t(k)];
    const auto& a = r.instrument.mounting.accel[std::size_t(k)];
    if ((g.input - m.gyro[std::size_t(k)].input).norm() > 1e-9 || (g.spin - m.gyro[std::size_t(k)].spin).norm() > 1e-9 ||
        (g.output - m.gyro[std::size_t(k)].output).norm() > 1e-9 || (a.input - m.accel[std::size_t(k)].input).norm() > 1e-9 ||
        (a.cross1 - m.accel[std::size_t(k)].cross1).norm() > 1e-9 || (a.cross2 - m.accel[std::size_t(k)].cross2).norm() > 1e-9)
      throw GeometryError("the reduced-equation method is written for the source's mounting (docs/mounting.md); this instrument's differs");
  }
  // Each body axis up and down, static and turning.
  int stat[3][2], turn[3][2];
  std::string missing;
  for (int j = 0; j < 3; ++j)
    for (int s = 0; s < 2; ++s) {
      const Vec3 v = (s == 0 ? 1.0 : -1.0) * Vec3::Unit(j);
      stat[j][s] = find_position(r, v, false);
      turn[j][s] = find_position(r, v, true);
      const std::string name = std::string(s == 0 ? "+" : "-") + "B" + std::to_string(j + 1) + " up";
      if (stat[j][s] < 0) missing += (missing.empty() ? "" : ", ") + name + " static";
      if (turn[j][s] < 0) missing += (missing.empty() ? "" : ", ") + name + " turning about the vertical";
    }
  if (!missing.empty())
    throw GeometryError("the reduced-equation method needs each body axis up and down, static and turning; the plan \"" +
                        r.plan.name + "\" lacks: " + missing);

  const double W = r.plan.earth.earth_rate_rad_s, phi = r.plan.earth.latitude_rad, g = r.plan.earth.gravity_m_s2;
  const double dtheta = r.instrument.gyro_pulse_weight_rad, D1 = r.instrument.accel_pulses_per_s_per_mps2;
  auto dt = [&](int i) { return r.positions[std::size_t(i)].clock_counts / r.plan.clock_hz; };
  auto gyro_rate = [&](int i, int k) { return r.positions[std::size_t(i)].gyro_pulses[std::size_t(k)] / dt(i); };
  auto accel_rate = [&](int i, int k) {
    const auto& p = r.positions[std::size_t(i)];
    return (p.accel_n2[std::size_t(k)] - p.accel_n1[std::size_t(k)]) / dt(i);
  };
  auto axis_of = [](const Vec3& v) {
    for (int j = 0; j < 3; ++j)
      if (std::abs(v[j]) > 0.5) return j;
    return 0;
  };

  ReducedEstimates out{Eigen::VectorXd::Zero(kCoefficientCount), std::vector<bool>(kCoefficientCount, false)};
  auto set = [&](int flat, double si) {
    out.estimate[flat] = si / coefficient_info(flat).display_unit_si;
    out.estimated[std::size_t(flat)] = true;
  };
  for (int k = 0; k < 3; ++k) {
    // Gyro k: input axis B_k.
    const double rate_turn = std::abs(r.plan.positions[std::size_t(turn[k][0])].rate_rad_s);
    const double S1 = (gyro_rate(stat[k][0], k) + gyro_rate(stat[k][1], k)) * dtheta / 2.0;  // R / (1 + sf)
    const double S2 = (gyro_rate(turn[k][0], k) - gyro_rate(turn[k][1], k)) * dtheta / 2.0;  // (wT + W sin phi) / (1 + sf)
    const double one_plus_sf = (rate_turn + W * std::sin(phi)) / S2;
    set(gyro_index(k, kGyroScaleFactor), one_plus_sf - 1.0);
    // The spin and output axes are body axes, either way along them (gyro 3's output is -B1): the
    // pair of turns measures G.B_j, which is the misalignment times the axis's sign.
    for (const auto& [axis, term] : {std::pair<Vec3, int>{m.gyro[std::size_t(k)].spin, kGyroMisalignmentS},
                                     std::pair<Vec3, int>{m.gyro[std::size_t(k)].output, kGyroMisalignmentO}}) {
      const int j = axis_of(axis);
      const double rate = std::abs(r.plan.positions[std::size_t(turn[j][0])].rate_rad_s);
      const double d = (gyro_rate(turn[j][0], k) - gyro_rate(turn[j][1], k)) * dtheta * one_plus_sf / 2.0;
      set(gyro_index(k, term), d / (rate + W * std::sin(phi)) / axis[j]);
    }
    // Bias last: the misaligned input axis picks up horizontal earth rate in the static pair,
    // which the up and down positions need not cancel; remove it with the misalignments just found.
    const auto& axes = m.gyro[std::size_t(k)];
    const Vec3 G = (axes.input + out.estimate[gyro_index(k, kGyroMisalignmentS)] * axes.spin +
                    out.estimate[gyro_index(k, kGyroMisalignmentO)] * axes.output)
                       .normalized();
    const auto w_body = [&](int i) { return Vec3(r.plan.positions[std::size_t(i)].T_mount.transpose() * r.plan.earth.earth_rate_earth()); };
    const double pickup = 0.5 * (w_body(stat[k][0]) + w_body(stat[k][1])).dot(G);
    set(gyro_index(k, kGyroBias), S1 * one_plus_sf - pickup);
    // Accelerometer k: input axis B_k, cross axes as mounted.
    const double up = accel_rate(stat[k][0], k), down = accel_rate(stat[k][1], k);
    const double D1eff = (up - down) / (2.0 * g);  // D1 (1 + sf)
    set(accel_index(k, kAccelScaleFactor), D1eff / D1 - 1.0);
    set(accel_index(k, kAccelBias), -(up + down) / (2.0 * D1eff));
    for (const auto& [axis, term] : {std::pair<Vec3, int>{m.accel[std::size_t(k)].cross1, kAccelMisalignment1},
                                     std::pair<Vec3, int>{m.accel[std::size_t(k)].cross2, kAccelMisalignment2}}) {
      const int j = axis_of(axis);
      const double d = (accel_rate(stat[j][0], k) - accel_rate(stat[j][1], k)) / 2.0;
      set(accel_index(k, term), d / (D1eff * g) / axis[j]);
    }
  }
  return out;
}

}  // namespace isu
