#include "navigate/trajectory.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/orientation.h"
#include "models/units.h"
#include "navigate/rest_error_model.h"

namespace isu {
namespace {

constexpr std::size_t kMaxSamples = 1000000;

Mat3 about_down(double a) {
  Mat3 R;
  R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return R;
}

double wrapped(double a) { return std::remainder(a, 2.0 * unit::kPi); }

Trajectory legs_from_json(const nlohmann::json& j, const std::string& label, double latitude_rad, const Mat3& C0, double step_s) {
  const JsonObject top(j, label);
  top.allow_only({"schema", "heading", "legs", "comment"});
  if (top.get_string("schema") != "isu.trajectory/1")
    throw InputError(top.path("schema"), "\"" + excerpt(top.get_string("schema")) + "\"; allowed: isu.trajectory/1");
  const double heading = top.has("heading") ? top.get_quantity("heading", dim::kAngle, "90 deg, 1.57 rad") : 0.0;
  const nlohmann::json& legs_json = top.raw("legs");
  if (!legs_json.is_array() || legs_json.empty())
    throw InputError(top.path("legs"), "not a non-empty array; allowed: an array of legs, each with its duration");
  std::vector<TrajectoryLeg> legs;
  double speed = 0.0, climb = 0.0, psi = heading;
  for (std::size_t i = 0; i < legs_json.size(); ++i) {
    const JsonObject leg(legs_json[i], top.path("legs") + "[" + std::to_string(i) + "]");
    leg.allow_only({"duration", "speed", "turn_rate", "heading", "climb_rate", "comment"});
    TrajectoryLeg l;
    l.duration_s = leg.get_positive_quantity("duration", dim::kTime, "2 min, 120 s");
    l.end_speed_m_s = leg.has("speed") ? leg.get_non_negative_quantity("speed", dim::kVelocity, "50 m/s") : speed;
    if (leg.has("turn_rate") && leg.has("heading"))
      throw InputError(leg.path("heading"), "given with turn_rate; allowed: one of them (the heading at the leg's end, or the rate)");
    if (leg.has("turn_rate")) l.turn_rate_rad_s = leg.get_quantity("turn_rate", dim::kAngularRate, "3 deg/s");
    if (leg.has("heading")) l.turn_rate_rad_s = wrapped(leg.get_quantity("heading", dim::kAngle, "90 deg") - psi) / l.duration_s;
    l.end_climb_rate_m_s = leg.has("climb_rate") ? leg.get_quantity("climb_rate", dim::kVelocity, "5 m/s, -2 m/s") : climb;
    if (std::abs(l.turn_rate_rad_s) > 1.0)
      throw InputError(leg.path("turn_rate"), format_number(l.turn_rate_rad_s / unit::kDeg) + " deg/s; allowed: up to 57 deg/s");
    if (l.end_speed_m_s > 3000.0) throw InputError(leg.path("speed"), format_number(l.end_speed_m_s) + " m/s; allowed: up to 3000 m/s");
    if (std::abs(l.end_climb_rate_m_s) > 1000.0)
      throw InputError(leg.path("climb_rate"), format_number(l.end_climb_rate_m_s) + " m/s; allowed: -1000 to 1000 m/s");
    speed = l.end_speed_m_s;
    climb = l.end_climb_rate_m_s;
    psi += l.turn_rate_rad_s * l.duration_s;
    legs.push_back(l);
  }
  return trajectory_from_legs(legs, latitude_rad, heading, C0, step_s);
}

Trajectory recorded_from_text(const std::string& text, const std::string& path, const std::string& field) {
  Trajectory t;
  t.source = path;
  t.recorded = true;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    for (char& c : line)
      if (c == ',') c = ' ';
    std::istringstream fields(line);
    std::vector<std::string> words;
    for (std::string w; fields >> w;) words.push_back(w);
    if (words.empty()) continue;
    const std::string where = field + ": " + excerpt(path) + ": line " + std::to_string(line_no);
    if (t.samples.empty() && !parse_decimal(words[0])) continue;  // a header
    if (words.size() != 7)
      throw InputError(where, std::to_string(words.size()) + " fields; allowed: 7 (t_s, latitude_deg, longitude_deg, altitude_m, roll_deg, pitch_deg, yaw_deg)");
    double v[7];
    for (int i = 0; i < 7; ++i) {
      const auto d = parse_decimal(words[std::size_t(i)]);
      if (!d) throw InputError(where, "\"" + excerpt(words[std::size_t(i)]) + "\" is not a decimal number");
      v[i] = *d;
    }
    if (std::abs(v[1]) > 89.0 || std::abs(v[2]) > 360.0 || std::abs(v[3]) > 1e5)
      throw InputError(where, "latitude, longitude or altitude out of range; allowed: |latitude| <= 89 deg, |longitude| <= 360 deg, "
                              "|altitude| <= 100 km");
    if (!t.samples.empty() && !(v[0] > t.samples.back().t_s))
      throw InputError(where, "time " + format_number(v[0]) + " s does not increase; allowed: strictly increasing times");
    if (t.samples.empty() && v[0] != 0.0) throw InputError(where, "the first time is " + format_number(v[0]) + " s; allowed: 0");
    if (t.samples.size() >= kMaxSamples) throw InputError(where, "more than 1e6 samples; allowed: up to 1e6");
    TrajectorySample s;
    s.t_s = v[0];
    s.latitude_rad = v[1] * unit::kDeg;
    s.longitude_rad = v[2] * unit::kDeg;
    s.height_m = v[3];
    s.C_ned_from_body = ned_from_uen() * matrix_from_yaw_pitch_roll(v[6] * unit::kDeg, v[5] * unit::kDeg, v[4] * unit::kDeg);
    t.samples.push_back(s);
  }
  if (t.samples.size() < 2) throw InputError(field, "\"" + excerpt(path) + "\" holds " + std::to_string(t.samples.size()) + " samples; allowed: two or more");
  return t;
}

}  // namespace

Trajectory trajectory_from_legs(const std::vector<TrajectoryLeg>& legs, double latitude_rad, double heading_rad, const Mat3& C0,
                                double step_s) {
  Trajectory t;
  TrajectorySample s;
  s.latitude_rad = latitude_rad;
  s.C_ned_from_body = C0;
  t.samples.push_back(s);
  double speed = 0.0, climb = 0.0, psi = heading_rad, turned = 0.0, time = 0.0;
  for (const TrajectoryLeg& l : legs) {
    const double s0 = speed, c0 = climb, psi0 = psi, turned0 = turned;
    auto velocity_at = [&](double tau) {
      const double sp = s0 + (l.end_speed_m_s - s0) * tau / l.duration_s, cl = c0 + (l.end_climb_rate_m_s - c0) * tau / l.duration_s;
      const double hd = psi0 + l.turn_rate_rad_s * tau;
      return Vec3(sp * std::cos(hd), sp * std::sin(hd), -cl);
    };
    const long steps = std::max(1L, long(std::ceil(l.duration_s / step_s - 1e-9)));
    if (t.samples.size() + std::size_t(steps) > kMaxSamples)
      throw InputError("trajectory", "more than 1e6 samples at a step of " + format_number(step_s) + " s; allowed: up to 1e6 (a longer step)");
    const double dt = l.duration_s / double(steps);
    for (long k = 1; k <= steps; ++k) {
      const double tau = double(k) * dt;
      TrajectorySample n = t.samples.back();
      const Vec3 v = velocity_at(tau - 0.5 * dt);  // the midpoint rule for the position
      const EarthRadii R = wgs84_radii(n.latitude_rad);
      n.latitude_rad += v.x() / (R.north_m + n.height_m) * dt;
      n.longitude_rad += v.y() / ((R.east_m + n.height_m) * std::cos(n.latitude_rad)) * dt;
      n.height_m -= v.z() * dt;
      n.t_s = time + tau;
      n.C_ned_from_body = about_down(turned0 + l.turn_rate_rad_s * tau) * C0;
      t.samples.push_back(n);
    }
    speed = l.end_speed_m_s;
    climb = l.end_climb_rate_m_s;
    psi = psi0 + l.turn_rate_rad_s * l.duration_s;
    turned = turned0 + l.turn_rate_rad_s * l.duration_s;
    time += l.duration_s;
  }
  return t;
}

Trajectory load_trajectory(const std::string& path, const std::string& field, double latitude_rad, const Mat3& C0, double step_s) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_cannot_open(field, path, errno);
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '{') {
    Trajectory t = legs_from_json(parse_json_text(text, field + ": " + excerpt(path)), field + ": " + excerpt(path), latitude_rad, C0, step_s);
    t.source = path;
    return t;
  }
  return recorded_from_text(text, path, field);
}

}  // namespace isu
