#pragma once
/// \file
/// Quantities with units, as every JSON input and --set value carries them
/// ("0.1 deg/h", "6.7e-6 g", "3e-5 rad", "12 arcsec", "254 pulses/s/g", "1e-4").
/// Each is converted to SI (rad, s, m, pulse) exactly once, here, at parse time.
/// Angles are kept as a dimension of their own so that "deg/h" and "1/h" differ.
#include <string>
#include <optional>
#include <string_view>

namespace isu {

/// Exponents of rad, s, m and pulse, stored doubled so that square roots (deg/sqrt(h),
/// the unit of angle random walk) stay exact: {2, -1, 0, 0} is rad/s^(1/2).
struct Dimension {
  int angle = 0;  ///< Doubled exponent of rad.
  int time = 0;  ///< Doubled exponent of s.
  int length = 0;  ///< Doubled exponent of m.
  int pulse = 0;  ///< Doubled exponent of pulse.
  /// Equal exponents.
  friend bool operator==(const Dimension&, const Dimension&) = default;
};

namespace dim {
inline constexpr Dimension kNone{};  ///< Dimensionless.
inline constexpr Dimension kAngle{2, 0, 0, 0};  ///< rad
inline constexpr Dimension kTime{0, 2, 0, 0};  ///< s
inline constexpr Dimension kAngularRate{2, -2, 0, 0};  ///< rad/s
inline constexpr Dimension kAcceleration{0, -4, 2, 0};  ///< m/s^2
inline constexpr Dimension kLength{0, 0, 2, 0};  ///< m: a navigation error
inline constexpr Dimension kVelocity{0, -2, 2, 0};  ///< m/s: an accelerometer's velocity quantum
/// gyro unbalance: angular rate per acceleration, e.g. deg/h/g
inline constexpr Dimension kRatePerAccel{2, 2, -2, 0};
/// gyro compliance: angular rate per acceleration squared, e.g. deg/h/g^2
inline constexpr Dimension kRatePerAccel2{2, 6, -4, 0};
/// gyro dynamic coupling Q: angular rate per angular rate squared, e.g. 1/(deg/h)
inline constexpr Dimension kPerRate{-2, 2, 0, 0};
/// accelerometer second- and third-order coefficients: g/g^2 = 1/g, g/g^3 = 1/g^2
inline constexpr Dimension kPerAccel{0, 4, -2, 0};
inline constexpr Dimension kPerAccel2{0, 8, -4, 0};  ///< accelerometer third-order coefficient: 1/g^2
inline constexpr Dimension kAnglePerPulse{2, 0, 0, -2};  ///< a gyro's pulse weight: rad/pulse
inline constexpr Dimension kPulsePerSecondPerAccel{0, 2, -2, 2};  ///< an accelerometer's scale factor: pulse/s per m/s^2
inline constexpr Dimension kPulse{0, 0, 0, 2};  ///< pulse
inline constexpr Dimension kFrequency{0, -2, 0, 0};  ///< Hz
/// angle random walk (deg/sqrt(h)) and velocity random walk ((m/s)/sqrt(h))
inline constexpr Dimension kAngleRandomWalk{2, -1, 0, 0};
inline constexpr Dimension kVelocityRandomWalk{0, -3, 2, 0};  ///< velocity random walk: (m/s)/sqrt(s)
/// rate random walk (deg/h/sqrt(h)) and acceleration random walk
inline constexpr Dimension kRateRandomWalk{2, -3, 0, 0};
inline constexpr Dimension kAccelRandomWalk{0, -5, 2, 0};  ///< acceleration random walk: (m/s^2)/sqrt(s)
/// power spectral densities (one-sided), per Hz: rate^2/Hz, angle^2/Hz, acceleration^2/Hz
inline constexpr Dimension kRatePsd{4, -2, 0, 0};
inline constexpr Dimension kAnglePsd{4, 2, 0, 0};  ///< angle^2/Hz
inline constexpr Dimension kAccelPsd{0, -6, 4, 0};  ///< (m/s^2)^2/Hz
}  // namespace dim

/// A quantity read from text: its SI value and dimension.
struct ParsedQuantity {
  double value_si = 0.0;  ///< The value in SI.
  Dimension dimension;  ///< Its dimension.
  bool unit_given = false;  ///< Whether the text gave a unit (a bare number has none).
};

/// The length of the decimal number at the start of `text`: [+-] digits [. digits] [e [+-] digits]
/// (or [+-] . digits ...); 0 when there is none. Hexadecimal ("0x10"), "inf" and "nan" are not
/// decimal numbers.
std::size_t decimal_prefix_length(std::string_view text);

/// The whole of `text` as a finite decimal number, or nothing.
std::optional<double> parse_decimal(std::string_view text);

/// Parses "<number> [unit expression]". Throws InputError(field, ...) on a
/// malformed number or an unknown unit.
ParsedQuantity parse_quantity_text(std::string_view text, const std::string& field);

/// Parses and checks the dimension. A bare 0 is accepted for any dimension
/// ("zero is zero in every unit"); any other bare number only for a
/// dimensionless quantity. `examples` lists allowed units for the message.
double parse_quantity(std::string_view text, Dimension expected, const std::string& field,
                      std::string_view examples);

/// A dimension in words, for messages: "angular rate", "acceleration", ...
std::string describe_dimension(Dimension d);

/// The SI unit of a dimension as text: "rad/s", "m/s^2", "rad/s^(1/2)", "s^2/m" ("" when dimensionless).
std::string si_unit(Dimension d);
/// A value in SI with its unit, for messages: "4.8e-07 rad/s".
std::string format_si(double value_si, Dimension d);

/// The range every quantity of a dimension must lie in, at the point where it is read: its magnitude is
/// zero or from kMinQuantityMagnitudeSi to max_quantity_magnitude_si(d). The limits are physical (no
/// rate above 1e4 rad/s, no acceleration above 1e6 m/s^2, no time beyond 1e10 s, no angle beyond 1e4 rad;
/// 1e12 in SI for the other dimensions) and keep every sum of squares isu forms far from overflow.
/// docs/hardening.md lists them.
inline constexpr double kMinQuantityMagnitudeSi = 1e-30;
/// The largest magnitude (SI) a quantity of dimension `d` may have.
double max_quantity_magnitude_si(Dimension d);
/// Throws InputError(field, ...) naming `text`, the value in SI and the range when `value_si` is out of it.
void check_quantity_range(double value_si, Dimension d, const std::string& field, std::string_view text);

/// A number for messages: shortest "%g"-style text (100, 0.5, 1.2e-05).
std::string format_number(double v, int significant_digits = 6);

/// "<number> <unit_text>" that parse_quantity reads back as exactly `value_si` (the number found among
/// the doubles next to value_si / (1 unit_text), in the fewest digits that round-trip), for files isu
/// writes and reads again: a plan's gravity, earth rate and rates. Throws InputError for a unit_text
/// parse_quantity does not know.
std::string exact_quantity_text(double value_si, const std::string& unit_text);
/// The number x with x * (1 unit_text) == value_si exactly, where one is near value_si / (1 unit_text).
double number_in_unit(double value_si, const std::string& unit_text);
/// The same for a factor given as a number: the x next to value / factor with x * factor == value
/// (value / factor itself when none of its neighbours gives it back).
double exact_quotient(double value, double factor);
/// A number whose text reads back as exactly `v` (the fewest of 15..17 significant digits that do).
std::string round_trip_number(double v);

// Unit constants (SI values of common units), for code and tests.
namespace unit {
inline constexpr double kPi = 3.14159265358979323846;  ///< pi
inline constexpr double kDeg = kPi / 180.0;  ///< One degree (rad).
inline constexpr double kArcsec = kDeg / 3600.0;  ///< One arcsecond (rad).
inline constexpr double kArcmin = kDeg / 60.0;  ///< One arcminute (rad).
inline constexpr double kHour = 3600.0;  ///< One hour (s).
inline constexpr double kMinute = 60.0;  ///< One minute (s).
inline constexpr double kDegPerHour = kDeg / kHour;  ///< One degree per hour (rad/s).
inline constexpr double kStandardGravity = 9.80665;  ///< m/s^2: the unit "g"
inline constexpr double kFoot = 0.3048;              ///< m
}  // namespace unit

}  // namespace isu
