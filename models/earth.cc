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
  if (!std::isfinite(earth.gravity_m_s2) || earth.gravity_m_s2 <= 0.0)
    throw InputError(gravity_field, format_number(earth.gravity_m_s2) + " m/s^2: gravity must be positive");
  if (!std::isfinite(earth.earth_rate_rad_s) || earth.earth_rate_rad_s <= 0.0)
    throw InputError(earth_rate_field, format_number(earth.earth_rate_rad_s / unit::kDegPerHour) +
                                           " deg/h: the earth rate must be positive");
}

}  // namespace isu
