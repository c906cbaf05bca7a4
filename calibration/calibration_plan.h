#pragma once
// A multi-position calibration test (isu.plan/1): the laboratory (latitude, g, earth rate),
// the frequency-counter clock, and for each position the ISU orientation (test-table angles,
// a matrix or yaw/pitch/roll), whether the table is static or turns at a constant rate about
// its rotary axis for whole turns (Section 2.1.5), and the data time. A plan may name which
// coefficient groups it is meant to estimate; the solve holds the others at their nominal values.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>  // the readers and writers here take and give JSON; their files include json.hpp

#include "models/earth.h"
#include "models/test_table.h"

namespace isu {

struct PlanPosition {
  std::string name;
  Mat3 T_mount = Mat3::Identity();  // body orientation at rotary angle 0 (T = R_U(rotary) T_mount is absorbed)
  double rate_rad_s = 0.0;          // table rate about the rotary axis (0: static)
  Vec3 rotary_axis_body = Vec3::UnitZ();
  double data_time_s = 0.0;         // whole turns when rotating
  int turns = 0;
  // How the file gave the orientation, kept so that the plan written back reads the same and as its
  // laboratory wrote it: test-table angles (trunnion, rotary, outer, inner) or yaw, pitch and roll, in
  // degrees; neither: the matrix T_mount.
  std::optional<std::array<double, 4>> table_deg;
  std::optional<std::array<double, 3>> yaw_pitch_roll_deg;
  // Body orientation at time t (the table turns about its rotary axis).
  Mat3 orientation_at(double t) const;
};

struct CalibrationPlan {
  std::string name;
  std::string comment;
  Earth earth;
  double clock_hz = 1e6;  // frequency-counter time base
  std::vector<PlanPosition> positions;
  // Groups to estimate per kind (empty: every term); e.g. {"bias", "scale_factor", "misalignment"}.
  std::vector<std::string> estimate_gyro, estimate_accelerometer;
};

CalibrationPlan parse_calibration_plan(const nlohmann::json& j, const std::string& label);
// The plan as isu.plan/1, read back by parse_calibration_plan as exactly this plan (every number in
// the fewest digits that round-trip; each orientation as it was given; a rotary axis the
// orientation's form does not imply written, for a turning position, as "rotary_axis_body").
nlohmann::json calibration_plan_to_json(const CalibrationPlan& plan);
CalibrationPlan load_calibration_plan(const std::string& path, const std::string& field = "plan");

}  // namespace isu
