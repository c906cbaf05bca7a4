#include "models/units.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>
#include <utility>

#include "models/input_error.h"

namespace isu {
namespace {

struct UnitDef {
  const char* name;
  double si;
  Dimension dim;
};

// Longest names first where one is a prefix of another is not needed: names are
// matched whole (the tokenizer cuts at operators and spaces).
const std::vector<UnitDef>& unit_table() {
  static const std::vector<UnitDef> table = {
      {"rad", 1.0, dim::kAngle},
      {"mrad", 1e-3, dim::kAngle},
      {"urad", 1e-6, dim::kAngle},
      {"\xC2\xB5rad", 1e-6, dim::kAngle},
      {"deg", unit::kDeg, dim::kAngle},
      {"\xC2\xB0", unit::kDeg, dim::kAngle},
      {"arcmin", unit::kArcmin, dim::kAngle},
      {"arcsec", unit::kArcsec, dim::kAngle},
      {"s", 1.0, dim::kTime},
      {"sec", 1.0, dim::kTime},
      {"ms", 1e-3, dim::kTime},
      {"min", unit::kMinute, dim::kTime},
      {"h", unit::kHour, dim::kTime},
      {"hr", unit::kHour, dim::kTime},
      {"hour", unit::kHour, dim::kTime},
      {"Hz", 1.0, dim::kFrequency},
      {"cps", 1.0, dim::kFrequency},
      {"m", 1.0, Dimension{0, 0, 2, 0}},
      {"mm", 1e-3, Dimension{0, 0, 2, 0}},
      {"ft", 0.3048, Dimension{0, 0, 2, 0}},
      {"km", 1e3, Dimension{0, 0, 2, 0}},
      {"nmi", 1852.0, Dimension{0, 0, 2, 0}},  // the international nautical mile
      {"g", unit::kStandardGravity, dim::kAcceleration},
      {"mg", 1e-3 * unit::kStandardGravity, dim::kAcceleration},
      {"ug", 1e-6 * unit::kStandardGravity, dim::kAcceleration},
      {"\xC2\xB5g", 1e-6 * unit::kStandardGravity, dim::kAcceleration},
      {"ppm", 1e-6, dim::kNone},
      {"ppb", 1e-9, dim::kNone},
      {"%", 1e-2, dim::kNone},
      {"pulse", 1.0, dim::kPulse},
      {"pulses", 1.0, dim::kPulse},
  };
  return table;
}

std::string known_units() {
  std::string s;
  for (const auto& u : unit_table()) {
    if (!s.empty()) s += ", ";
    s += u.name;
  }
  return s;
}

Dimension combine(Dimension a, Dimension b, int sign) {
  return {a.angle + sign * b.angle, a.time + sign * b.time, a.length + sign * b.length,
          a.pulse + sign * b.pulse};
}
Dimension scale(Dimension a, int p) { return {a.angle * p, a.time * p, a.length * p, a.pulse * p}; }
bool halvable(Dimension a) { return a.angle % 2 == 0 && a.time % 2 == 0 && a.length % 2 == 0 && a.pulse % 2 == 0; }
Dimension halve(Dimension a) { return {a.angle / 2, a.time / 2, a.length / 2, a.pulse / 2}; }

// Recursive-descent parser for unit expressions:
//   expr   := factor (('*' | '/' | ' ') factor)*
//   factor := atom ('^' signed-int)?
//   atom   := name | '1' | '(' expr ')' | ('sqrt' | 'rt') '(' expr ')' | '\u221a' atom
class UnitParser {
 public:
  UnitParser(std::string_view s, const std::string& field, std::string_view whole)
      : s_(s), field_(field), whole_(whole) {}

  std::pair<double, Dimension> parse() {
    auto r = expr();
    skip_space();
    if (pos_ != s_.size()) fail("unexpected '" + std::string(s_.substr(pos_)) + "'");
    return r;
  }

 private:
  void skip_space() {
    while (pos_ < s_.size() && s_[pos_] == ' ') ++pos_;
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(field_, "cannot read the unit of \"" + excerpt(whole_) + "\" (" + why +
                                 "); known units: " + known_units() +
                                 ", combined with '/', '*', '^' and parentheses");
  }
  std::pair<double, Dimension> expr() {
    auto [value, d] = factor();
    for (;;) {
      skip_space();
      if (pos_ >= s_.size() || s_[pos_] == ')') break;
      int sign = 1;
      if (s_[pos_] == '/') {
        sign = -1;
        ++pos_;
      } else if (s_[pos_] == '*') {
        ++pos_;
      }
      auto [v2, d2] = factor();
      value = sign > 0 ? value * v2 : value / v2;
      d = checked(combine(d, d2, sign));
    }
    return {value, d};
  }
  std::pair<double, Dimension> factor() {
    auto [value, d] = atom();
    skip_space();
    if (pos_ < s_.size() && s_[pos_] == '^') {
      ++pos_;
      std::size_t start = pos_;
      if (pos_ < s_.size() && (s_[pos_] == '-' || s_[pos_] == '+')) ++pos_;
      while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
      const std::string digits(s_.substr(start, pos_ - start));
      if (digits.empty() || digits == "-" || digits == "+") fail("'^' needs a whole number");
      // A unit power is small; reading at most two digits keeps the integer arithmetic exact (a
      // fuzzer found "deg^66666666666h" escaping std::stoi).
      const std::size_t sign_chars = (digits[0] == '-' || digits[0] == '+') ? 1 : 0;
      const int p = digits.size() - sign_chars <= 2 ? std::stoi(digits) : kMaxPower + 1;
      if (p < -kMaxPower || p > kMaxPower)
        fail("the power '" + excerpt(digits) + "' is not between -" + std::to_string(kMaxPower) + " and " +
             std::to_string(kMaxPower));
      value = std::pow(value, p);
      d = checked(scale(d, p));
    }
    return {value, d};
  }
  // Nested powers multiply; bounding every intermediate dimension keeps the sums of ints far from overflow.
  Dimension checked(Dimension d) const {
    for (int e : {d.angle, d.time, d.length, d.pulse})
      if (e < -kMaxDimension || e > kMaxDimension) fail("the unit's powers exceed " + std::to_string(kMaxDimension / 2));
    return d;
  }
  static constexpr int kMaxPower = 9;
  static constexpr int kMaxDimension = 64;  // in half powers: units to the 32nd at most
  std::pair<double, Dimension> atom() {
    // Every recursion passes through here; a bounded depth keeps "((((...deg...))))" off the stack's end
    // (the fuzzer's fourth finding, a stack overflow).
    struct DepthGuard {
      int& depth;
      explicit DepthGuard(int& d) : depth(++d) {}
      ~DepthGuard() { --depth; }
    } guard(depth_);
    if (depth_ > kMaxNesting) fail("nested deeper than " + std::to_string(kMaxNesting) + " levels");
    skip_space();
    if (pos_ >= s_.size()) fail("a unit name is missing");
    if (s_[pos_] == '(') {
      ++pos_;
      auto r = expr();
      skip_space();
      if (pos_ >= s_.size() || s_[pos_] != ')') fail("missing ')'");
      ++pos_;
      return r;
    }
    if (s_[pos_] == '1') {
      ++pos_;
      return {1.0, dim::kNone};
    }
    for (const char* root : {"sqrt(", "rt(", "\xE2\x88\x9A"}) {  // sqrt(h), rt(h), and the sign U+221A
      const std::string_view r(root);
      if (s_.substr(pos_, r.size()) != r) continue;
      pos_ += r.size();
      std::pair<double, Dimension> inner;
      if (r.back() == '(') {
        inner = expr();
        skip_space();
        if (pos_ >= s_.size() || s_[pos_] != ')') fail("missing ')'");
        ++pos_;
      } else {
        inner = atom();
      }
      if (!halvable(inner.second)) fail("cannot take the square root of a unit that is already a square root");
      return {std::sqrt(inner.first), halve(inner.second)};
    }
    std::size_t start = pos_;
    while (pos_ < s_.size() && s_[pos_] != ' ' && s_[pos_] != '/' && s_[pos_] != '*' && s_.substr(pos_, 3) != "\xE2\x88\x9A" &&
           s_[pos_] != '^' && s_[pos_] != '(' && s_[pos_] != ')')
      ++pos_;
    const std::string_view name = s_.substr(start, pos_ - start);
    for (const auto& u : unit_table())
      if (name == u.name) return {u.si, u.dim};
    fail("unknown unit '" + excerpt(name) + "'");
  }

  static constexpr int kMaxNesting = 32;
  std::string_view s_;
  std::size_t pos_ = 0;
  int depth_ = 0;
  const std::string& field_;
  std::string_view whole_;
};

}  // namespace

std::string format_number(double v, int significant_digits) {
  std::ostringstream os;
  os.precision(significant_digits);
  os << v;
  return os.str();
}

std::string round_trip_number(double v) {
  for (int digits = 15; digits <= 17; ++digits) {
    const std::string t = format_number(v, digits);
    if (const auto back = parse_decimal(t); back && *back == v) return t;
  }
  return format_number(v, 17);
}

double number_in_unit(double value_si, const std::string& unit_text) {
  const ParsedQuantity one = parse_quantity_text("1 " + unit_text, "number_in_unit");
  if (!(one.value_si > 0.0)) throw InputError("number_in_unit", "\"" + unit_text + "\" has no positive size; allowed: a unit");
  // parse_quantity reads "<x> unit" as x * factor.
  return exact_quotient(value_si, one.value_si);
}

double exact_quotient(double value, double factor) {
  const double x = value / factor;
  if (x * factor == value) return x;
  double down = x, up = x;
  for (int i = 0; i < 8; ++i) {
    up = std::nextafter(up, INFINITY);
    down = std::nextafter(down, -INFINITY);
    if (up * factor == value) return up;
    if (down * factor == value) return down;
  }
  return x;
}

std::string exact_quantity_text(double value_si, const std::string& unit_text) {
  return round_trip_number(number_in_unit(value_si, unit_text)) + " " + unit_text;
}

std::string describe_dimension(Dimension d) {
  if (d == dim::kNone) return "dimensionless";
  if (d == dim::kAngle) return "an angle";
  if (d == dim::kTime) return "a time";
  if (d == dim::kAngularRate) return "an angular rate";
  if (d == dim::kAcceleration) return "an acceleration";
  if (d == dim::kRatePerAccel) return "an angular rate per acceleration";
  if (d == dim::kRatePerAccel2) return "an angular rate per acceleration squared";
  if (d == dim::kPerRate) return "a reciprocal angular rate";
  if (d == dim::kPerAccel) return "a reciprocal acceleration";
  if (d == dim::kPerAccel2) return "a reciprocal acceleration squared";
  if (d == dim::kAnglePerPulse) return "an angle per pulse";
  if (d == dim::kPulsePerSecondPerAccel) return "pulses per second per acceleration";
  if (d == dim::kPulse) return "a pulse count";
  std::ostringstream os;
  if (d == dim::kFrequency) return "a frequency";
  if (d == dim::kAngleRandomWalk) return "an angle random walk";
  if (d == dim::kVelocityRandomWalk) return "a velocity random walk";
  if (d == dim::kRateRandomWalk) return "a rate random walk";
  if (d == dim::kAccelRandomWalk) return "an acceleration random walk";
  if (d == dim::kRatePsd) return "an angular-rate power spectral density";
  if (d == dim::kAnglePsd) return "an angle power spectral density";
  if (d == dim::kAccelPsd) return "an acceleration power spectral density";
  os << "rad^" << d.angle / 2.0 << " s^" << d.time / 2.0 << " m^" << d.length / 2.0 << " pulse^" << d.pulse / 2.0;
  return os.str();
}

std::string si_unit(Dimension d) {
  if (d == dim::kFrequency) return "Hz";
  std::string up, down;
  auto add = [](std::string& side, const char* name, int doubled) {
    if (doubled == 0) return;
    if (!side.empty()) side += "*";
    side += name;
    const int a = std::abs(doubled);
    if (a == 2) return;
    // (std::string(...).append: GCC 12 warns falsely of overlap on "literal" + std::string here.)
    side += a % 2 == 0 ? std::string("^").append(std::to_string(a / 2)) : std::string("^(").append(std::to_string(a)).append("/2)");
  };
  for (const auto& [name, e] : {std::pair<const char*, int>{"rad", d.angle}, {"m", d.length}, {"pulse", d.pulse}, {"s", d.time}})
    add(e > 0 ? up : down, name, e);
  if (up.empty() && down.empty()) return "";
  if (down.empty()) return up;
  return (up.empty() ? "1" : up) + "/" + (down.find('*') == std::string::npos ? down : "(" + down + ")");
}

std::string format_si(double value_si, Dimension d) {
  const std::string u = si_unit(d);
  return format_number(value_si) + (u.empty() ? "" : " " + u);
}

double max_quantity_magnitude_si(Dimension d) {
  if (d == dim::kAngle) return 1e4;
  if (d == dim::kAngularRate) return 1e4;
  if (d == dim::kAcceleration) return 1e6;
  if (d == dim::kTime) return 1e10;
  return 1e12;
}

void check_quantity_range(double value_si, Dimension d, const std::string& field, std::string_view text) {
  const double m = std::abs(value_si), hi = max_quantity_magnitude_si(d);
  if (m == 0.0 || (m >= kMinQuantityMagnitudeSi && m <= hi)) return;
  throw InputError(field, "\"" + excerpt(text) + "\" (" + format_si(value_si, d) + ") is out of range for " +
                              describe_dimension(d) + "; allowed: 0, or a magnitude from " +
                              format_si(kMinQuantityMagnitudeSi, d) + " to " + format_si(hi, d));
}

std::size_t decimal_prefix_length(std::string_view t) {
  auto digits = [&](std::size_t i) {
    while (i < t.size() && t[i] >= '0' && t[i] <= '9') ++i;
    return i;
  };
  std::size_t i = 0;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  const std::size_t int_begin = i;
  i = digits(i);
  bool any = i > int_begin;
  if (i < t.size() && t[i] == '.') {
    const std::size_t frac_begin = i + 1;
    const std::size_t frac_end = digits(frac_begin);
    if (!any && frac_end == frac_begin) return 0;  // "." or "-." alone
    any = true;
    i = frac_end;
  }
  if (!any) return 0;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < t.size() && (t[j] == '+' || t[j] == '-')) ++j;
    const std::size_t exp_end = digits(j);
    if (exp_end > j) i = exp_end;  // "1e" alone keeps the e for the unit ("1 e"? no unit is "e")
  }
  return i;
}

std::optional<double> parse_decimal(std::string_view text) {
  const std::size_t n = decimal_prefix_length(text);
  if (n == 0 || n != text.size()) return std::nullopt;
  const std::string s(text);
  const double v = std::strtod(s.c_str(), nullptr);
  if (!std::isfinite(v)) return std::nullopt;
  return v;
}

ParsedQuantity parse_quantity_text(std::string_view text, const std::string& field) {
  std::string s(text);
  // trim
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) throw InputError(field, "empty value; expected a number with its unit");
  s = s.substr(first, s.find_last_not_of(" \t") - first + 1);
  const std::size_t n = decimal_prefix_length(s);
  if (n == 0)
    throw InputError(field, "\"" + excerpt(s) + "\" does not start with a finite decimal number; allowed: a decimal number and its unit, e.g. 10 min, 0.01 deg/h");
  if (n < s.size() && (s[n] == 'x' || s[n] == 'X') && s.find_first_of("0123456789") == n - 1)
    throw InputError(field, "\"" + excerpt(s) + "\" is hexadecimal; allowed: decimal numbers such as 16 or 1.6e1, with a unit");
  const double number = std::strtod(s.substr(0, n).c_str(), nullptr);
  if (!std::isfinite(number))
    throw InputError(field, "\"" + excerpt(s) + "\" is not a finite number; allowed: a finite decimal number and its unit, e.g. 10 min, 0.01 deg/h");
  std::string rest = s.substr(n);
  const auto r0 = rest.find_first_not_of(" \t");
  rest = r0 == std::string::npos ? std::string() : rest.substr(r0);
  ParsedQuantity q;
  if (rest.empty()) {
    q.value_si = number;
    return q;
  }
  // "1/(deg/h)": strtod took the 1; the unit expression starts at the operator.
  if (rest[0] == '/' || rest[0] == '*') rest.insert(0, 1, '1');
  UnitParser parser(rest, field, s);
  const auto [factor, d] = parser.parse();
  if (!std::isfinite(factor) || factor == 0.0)
    throw InputError(field, "the unit of \"" + excerpt(s) + "\" has a conversion factor beyond a double");
  q.value_si = number * factor;
  if (!std::isfinite(q.value_si)) throw InputError(field, "\"" + excerpt(s) + "\" is beyond a double in SI units");
  q.dimension = d;
  q.unit_given = true;
  return q;
}

double parse_quantity(std::string_view text, Dimension expected, const std::string& field,
                      std::string_view examples) {
  const ParsedQuantity q = parse_quantity_text(text, field);
  if (!q.unit_given) {
    if (q.value_si == 0.0) return 0.0;
    if (expected == dim::kNone) {
      check_quantity_range(q.value_si, expected, field, text);
      return q.value_si;
    }
    throw InputError(field, "\"" + excerpt(text) + "\" has no unit; expected " +
                                describe_dimension(expected) + " such as " + std::string(examples));
  }
  if (!(q.dimension == expected))
    throw InputError(field, "\"" + excerpt(text) + "\" is " + describe_dimension(q.dimension) +
                                "; expected " + describe_dimension(expected) + " such as " +
                                std::string(examples));
  check_quantity_range(q.value_si, expected, field, text);
  return q.value_si;
}

}  // namespace isu
