#include "imu_log/allan_term_text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "models/datasheet_noise.h"
#include "models/units.h"

namespace isu {

// "value +- sigma" with the one-sigma to two significant digits and the value to the same place.
std::string allan_value_and_sigma(double value, double sigma, const std::string& unit) {
  if (!(sigma > 0.0)) return format_number(value, 4) + " " + unit;
  const int place = int(std::floor(std::log10(sigma))) - 1;  // the second significant digit of sigma
  const int decimals = std::max(0, -place);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.*f +- %.*f", decimals, value, decimals, sigma);
  if (place > 0) {  // large numbers: round both to the place
    const double q = std::pow(10.0, place);
    std::snprintf(buf, sizeof buf, "%.0f +- %.0f", std::round(value / q) * q, std::round(sigma / q) * q);
  }
  return std::string(buf) + " " + unit;
}

// A term in the datasheet's units where the channel has units, else in the channel's own.
std::string allan_term_text(const ChannelAllan& c, const AllanTerm& t, double tau0) {
  if (!t.fitted && !t.resolved) return "-";
  if (!t.resolved) return "not resolved";
  if (c.unit == "rad/s" || c.unit == "m/s^2") {
    DatasheetNoise one;
    const std::string name = t.name;
    if (name == "random_walk") one.random_walk = t.value;
    else if (name == "bias_instability") one.bias_instability = t.value;
    else if (name == "rate_random_walk") one.rate_random_walk = t.value;
    else if (name == "quantization") one.quantization = t.value, one.sample_time_s = tau0;
    if (name != "rate_ramp") {
      const auto j = datasheet_noise_to_json(one, c.gyro);
      for (const auto& [k, v] : j.items())
        if (k != "sample_time" && k != "bias_instability_corner" && k != "bias_instability_low_corner") {
          // The datasheet's unit: the value's text is "<number> <unit>"; the one-sigma scales with it.
          const std::string text = v.get<std::string>();
          const auto sp = text.find(' ');
          const double shown = std::stod(text.substr(0, sp));
          return allan_value_and_sigma(shown, shown * t.one_sigma / t.value, text.substr(sp + 1));
        }
    }
  }
  return allan_value_and_sigma(t.value, t.one_sigma, c.unit);
}

}  // namespace isu
