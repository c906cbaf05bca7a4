#include "models/earth.h"

#include <cmath>

#include "models/input_error.h"
#include "models/units.h"

namespace isu {

Earth Earth::source_default() {
  return Earth{45.0 * unit::kDeg, unit::kStandardGravity, 15.0 * unit::kDegPerHour};
}

Vec3 Earth::earth_rate_unit_earth() const {
  return Vec3(std::sin(latitude_rad), 0.0, std::cos(latitude_rad));
}

void validate(const Earth& earth, const std::string& latitude_field, const std::string& gravity_field,
              const std::string& earth_rate_field) {
  const double lat_deg = earth.latitude_rad / unit::kDeg;
  if (!std::isfinite(lat_deg) || lat_deg < -90.0 || lat_deg > 90.0)
    throw InputError(latitude_field, format_number(lat_deg) + " deg is outside the allowed range -90..90 deg");
  // Documented limits (docs/hardening.md): a laboratory's gravity, 0.01 g to 10 g (as g -> 0 the
  // vertical, and every sensitivity normalised by g, loses its meaning), and an earth rate from
  // 0.001 to 10000 deg/h (gyrocompass alignment divides by it).
  const double g_in_g = earth.gravity_m_s2 / unit::kStandardGravity;
  if (!std::isfinite(g_in_g) || g_in_g < 0.01 || g_in_g > 10.0)
    throw InputError(gravity_field, format_number(earth.gravity_m_s2) + " m/s^2 is out of range; allowed: 0.01 g to 10 g (0.0981 to 98.1 m/s^2)");
  const double rate_deg_h = earth.earth_rate_rad_s / unit::kDegPerHour;
  if (!std::isfinite(rate_deg_h) || rate_deg_h < 1e-3 || rate_deg_h > 1e4)
    throw InputError(earth_rate_field, format_number(rate_deg_h) + " deg/h is out of range; allowed: 0.001 to 10000 deg/h");
}

Earth earth_from_text(double latitude_deg, const std::optional<std::string>& earth_rate, const std::optional<std::string>& gravity,
                      const EarthFields& fields) {
  Earth e = Earth::source_default();
  e.latitude_rad = latitude_deg * unit::kDeg;
  if (earth_rate) e.earth_rate_rad_s = parse_quantity(*earth_rate, dim::kAngularRate, fields.earth_rate, "15.041 deg/h");
  if (gravity) e.gravity_m_s2 = parse_quantity(*gravity, dim::kAcceleration, fields.gravity, "9.80665 m/s^2, 1 g");
  validate(e, fields.latitude, fields.gravity, fields.earth_rate);
  return e;
}

}  // namespace isu
