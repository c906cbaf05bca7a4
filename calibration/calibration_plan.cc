#include "calibration/calibration_plan.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/orientation.h"
#include "models/units.h"

namespace isu {

Mat3 PlanPosition::orientation_at(double t) const {
  if (rate_rad_s == 0.0) return T_mount;
  // T(t) = T(0) R_body(w t) about the rotary axis in body components (constant).
  return T_mount * rotation_about(rotary_axis_body, rate_rad_s * t);
}

namespace {
// A table angle, in degrees: ten turns either way is more than any table is set to.
constexpr double kMaxTableDeg = 3600.0;

std::vector<std::string> read_groups(const JsonObject& o, const std::string& key, const std::vector<std::string>& allowed) {
  std::vector<std::string> out;
  const auto& arr = o.raw(key);
  if (!arr.is_array()) throw InputError(o.path(key), "expected an array of term groups");
  for (const auto& v : arr) {
    if (!v.is_string()) throw InputError(o.path(key), "expected strings, got " + json_excerpt(v));
    const std::string g = v.get<std::string>();
    if (std::find(allowed.begin(), allowed.end(), g) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(o.path(key), "unknown group \"" + excerpt(g) + "\"; allowed: " + list);
    }
    out.push_back(g);
  }
  return out;
}

}  // namespace

CalibrationPlan parse_calibration_plan(const nlohmann::json& j, const std::string& label) {
  const JsonObject root(j, label);
  root.allow_only({"schema", "name", "comment", "latitude_deg", "gravity", "earth_rate", "clock", "estimate", "positions"});
  if (root.has("schema") && root.get_string("schema") != "isu.plan/1")
    throw InputError(root.path("schema"), "unknown schema \"" + root.get_string("schema") + "\"; allowed: isu.plan/1");
  CalibrationPlan plan;
  plan.name = root.has("name") ? root.get_string("name") : label;
  if (root.has("comment")) plan.comment = root.get_string("comment");
  plan.earth = Earth::source_default();
  if (root.has("latitude_deg")) plan.earth.latitude_rad = root.get_number("latitude_deg", -90.0, 90.0, "deg") * unit::kDeg;
  if (root.has("gravity")) plan.earth.gravity_m_s2 = root.get_quantity("gravity", dim::kAcceleration, "1 g, 9.80665 m/s^2");
  if (root.has("earth_rate")) plan.earth.earth_rate_rad_s = root.get_quantity("earth_rate", dim::kAngularRate, "15 deg/h");
  validate(plan.earth, root.path("latitude_deg"), root.path("gravity"), root.path("earth_rate"));
  if (root.has("clock")) {
    plan.clock_hz = root.get_positive_quantity("clock", dim::kFrequency, "1e6 Hz");
  }
  if (root.has("estimate")) {
    const JsonObject e = root.child("estimate");
    e.allow_only({"gyro", "accelerometer"});
    if (e.has("gyro"))
      plan.estimate_gyro = read_groups(e, "gyro", {"bias", "scale_factor", "unbalance", "compliance", "dynamic", "misalignment"});
    if (e.has("accelerometer"))
      plan.estimate_accelerometer = read_groups(e, "accelerometer", {"bias", "scale_factor", "second_order", "third_order", "misalignment"});
  }
  const auto& arr = root.raw("positions");
  if (!arr.is_array() || arr.empty()) throw InputError(root.path("positions"), "expected a non-empty array of positions");
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const JsonObject o(arr[i], root.path("positions[" + std::to_string(i) + "]"));
    o.allow_only({"name", "table_deg", "T", "yaw_pitch_roll_deg", "rotary_axis_body", "rotation", "data_time", "comment"});
    // With "T" or "yaw_pitch_roll_deg" the table turns about the up axis.
    PlanPosition p;
    p.name = o.has("name") ? o.get_string("name") : "position " + std::to_string(i + 1);
    const int given = int(o.has("table_deg")) + int(o.has("T")) + int(o.has("yaw_pitch_roll_deg"));
    if (given != 1) throw InputError(o.path("table_deg"), "give exactly one of \"table_deg\", \"T\" or \"yaw_pitch_roll_deg\"");
    TableAngles angles;
    Mat3 mount = nominal_case(1, plan.earth.latitude_rad).T_earth_from_body;  // B1 E, B2 N, B3 U on the inner gimbal
    if (o.has("table_deg")) {
      const JsonObject t = o.child("table_deg");
      t.allow_only({"trunnion", "rotary", "outer", "inner"});
      if (t.has("trunnion")) angles.trunnion_rad = t.get_number("trunnion", -kMaxTableDeg, kMaxTableDeg, "deg") * unit::kDeg;
      if (t.has("rotary")) angles.rotary_rad = t.get_number("rotary", -kMaxTableDeg, kMaxTableDeg, "deg") * unit::kDeg;
      if (t.has("outer")) angles.outer_rad = t.get_number("outer", -kMaxTableDeg, kMaxTableDeg, "deg") * unit::kDeg;
      if (t.has("inner")) angles.inner_rad = t.get_number("inner", -kMaxTableDeg, kMaxTableDeg, "deg") * unit::kDeg;
      p.table_deg = std::array<double, 4>{t.has("trunnion") ? t.get_number("trunnion") : 0.0, t.has("rotary") ? t.get_number("rotary") : 0.0,
                                          t.has("outer") ? t.get_number("outer") : 0.0, t.has("inner") ? t.get_number("inner") : 0.0};
      p.T_mount = table_orientation(angles, mount);
      p.rotary_axis_body = rotary_axis_body(angles, mount);
    } else if (o.has("T")) {
      p.T_mount = orientation_from_matrix(o.get_matrix3("T"), p.name, o.path("T")).T_earth_from_body;
      p.rotary_axis_body = p.T_mount.transpose() * Vec3::UnitX();  // the rotary axis is up
    } else {
      const auto v = o.get_number_array("yaw_pitch_roll_deg", 3, -kMaxTableDeg, kMaxTableDeg, "deg");
      p.T_mount = matrix_from_yaw_pitch_roll(v[0] * unit::kDeg, v[1] * unit::kDeg, v[2] * unit::kDeg);
      p.rotary_axis_body = p.T_mount.transpose() * Vec3::UnitX();
      p.yaw_pitch_roll_deg = std::array<double, 3>{v[0], v[1], v[2]};
    }
    if (o.has("rotary_axis_body")) {
      // A rotary axis of the body's own (a plan written from one built in code): a unit vector.
      const auto a = o.get_number_array("rotary_axis_body", 3, -1.0, 1.0, "");
      const Vec3 axis(a[0], a[1], a[2]);
      if (!(std::abs(axis.norm() - 1.0) <= 1e-9))
        throw InputError(o.path("rotary_axis_body"), "a vector of length " + format_number(axis.norm(), 12) + "; allowed: a unit vector (length 1 within 1e-9)");
      p.rotary_axis_body = axis;
    }
    if (o.has("rotation")) {
      const JsonObject r = o.child("rotation");
      r.allow_only({"rate", "turns"});
      p.rate_rad_s = r.get_quantity("rate", dim::kAngularRate, "12 deg/s");
      const double turns = r.get_number("turns");
      if (!(std::abs(p.rate_rad_s) > 0.0)) throw InputError(r.path("rate"), "a turning position needs a non-zero rate");
      if (turns < 1 || turns != std::floor(turns) || turns > 1e6)
        throw InputError(r.path("turns"), "whole turns only (Section 2.1.5): a whole number from 1 up, got " + format_number(turns));
      p.turns = int(turns);
      p.data_time_s = p.turns * 2.0 * unit::kPi / std::abs(p.rate_rad_s);
      if (o.has("data_time")) throw InputError(o.path("data_time"), "a turning position's data time follows from its turns; give one of the two");
    } else {
      p.data_time_s = o.get_positive_quantity("data_time", dim::kTime, "60 s, 10 min");
    }
    for (std::size_t k = 0; k < plan.positions.size(); ++k)
      if (plan.positions[k].name == p.name)
        throw InputError(o.path("name"), "\"" + excerpt(p.name) + "\" is also the name of positions[" + std::to_string(k) +
                                             "]; allowed: a name of its own for each position (readings are matched by it)");
    plan.positions.push_back(p);
  }
  return plan;
}

CalibrationPlan load_calibration_plan(const std::string& path, const std::string& field) {
  return parse_calibration_plan(read_json_file(path, field), path);
}

namespace {

// The rotary axis a position's form implies (what the reader sets before "rotary_axis_body").
Vec3 implied_rotary_axis(const PlanPosition& p, const Earth& earth) {
  if (p.table_deg) {
    const auto& a = *p.table_deg;
    const TableAngles angles{a[0] * unit::kDeg, a[1] * unit::kDeg, a[2] * unit::kDeg, a[3] * unit::kDeg};
    return rotary_axis_body(angles, nominal_case(1, earth.latitude_rad).T_earth_from_body);
  }
  return p.T_mount.transpose() * Vec3::UnitX();  // the rotary axis is up
}

}  // namespace

nlohmann::json calibration_plan_to_json(const CalibrationPlan& plan) {
  nlohmann::json j;
  j["schema"] = "isu.plan/1";
  j["name"] = plan.name;
  if (!plan.comment.empty()) j["comment"] = plan.comment;
  j["latitude_deg"] = exact_quotient(plan.earth.latitude_rad, unit::kDeg);  // the reader multiplies by the degree
  j["gravity"] = exact_quantity_text(plan.earth.gravity_m_s2, "m/s^2");
  j["earth_rate"] = exact_quantity_text(plan.earth.earth_rate_rad_s, "deg/h");
  j["clock"] = exact_quantity_text(plan.clock_hz, "Hz");
  if (!plan.estimate_gyro.empty() || !plan.estimate_accelerometer.empty()) {
    nlohmann::json e = nlohmann::json::object();
    if (!plan.estimate_gyro.empty()) e["gyro"] = plan.estimate_gyro;
    if (!plan.estimate_accelerometer.empty()) e["accelerometer"] = plan.estimate_accelerometer;
    j["estimate"] = e;
  }
  nlohmann::json positions = nlohmann::json::array();
  for (const PlanPosition& p : plan.positions) {
    nlohmann::json q;
    q["name"] = p.name;
    if (p.table_deg) {
      const auto& a = *p.table_deg;
      q["table_deg"] = {{"trunnion", a[0]}, {"rotary", a[1]}, {"outer", a[2]}, {"inner", a[3]}};
    } else if (p.yaw_pitch_roll_deg) {
      q["yaw_pitch_roll_deg"] = *p.yaw_pitch_roll_deg;
    } else {
      nlohmann::json T = nlohmann::json::array();
      for (int row = 0; row < 3; ++row) T.push_back({p.T_mount(row, 0), p.T_mount(row, 1), p.T_mount(row, 2)});
      q["T"] = T;
    }
    // The rotary axis matters to a turning position only (a static one never turns about it).
    if (p.rate_rad_s != 0.0 && p.rotary_axis_body != implied_rotary_axis(p, plan.earth))
      q["rotary_axis_body"] = {p.rotary_axis_body[0], p.rotary_axis_body[1], p.rotary_axis_body[2]};
    if (p.rate_rad_s != 0.0) q["rotation"] = {{"rate", exact_quantity_text(p.rate_rad_s, "deg/s")}, {"turns", p.turns}};
    else q["data_time"] = exact_quantity_text(p.data_time_s, "s");
    positions.push_back(q);
  }
  j["positions"] = positions;
  return j;
}

}  // namespace isu
