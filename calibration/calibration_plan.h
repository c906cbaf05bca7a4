#pragma once
/// \file
/// A multi-position calibration test (isu.plan/1): the laboratory (latitude, g, earth rate),
/// the frequency-counter clock, and for each position the ISU orientation (test-table angles,
/// a matrix or yaw/pitch/roll), whether the table is static or turns at a constant rate about
/// its rotary axis for whole turns (Section 2.1.5), and the data time. A plan may name which
/// coefficient groups it is meant to estimate; the solve holds the others at their nominal values.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>  // the readers and writers here take and give JSON; their files include json.hpp

#include "models/earth.h"
#include "models/test_table.h"

namespace isu {

/// One position of a calibration plan: the orientation, the table's rate and the data time.
struct PlanPosition {
  std::string name;  ///< The position's name.
  Mat3 T_mount = Mat3::Identity();  ///< body orientation at rotary angle 0 (T = R_U(rotary) T_mount is absorbed)
  double rate_rad_s = 0.0;          ///< table rate about the rotary axis (0: static)
  Vec3 rotary_axis_body = Vec3::UnitZ();  ///< The table's rotary axis in body components at rotary angle 0 (unit vector).
  double data_time_s = 0.0;         ///< whole turns when rotating
  int turns = 0;  ///< Whole turns of a turning position (0: static).
  /// How the file gave the orientation, kept so that the plan written back reads the same and as its
  /// laboratory wrote it: test-table angles (trunnion, rotary, outer, inner) or yaw, pitch and roll, in
  /// degrees; neither: the matrix T_mount.
  std::optional<std::array<double, 4>> table_deg;
  std::optional<std::array<double, 3>> yaw_pitch_roll_deg;  ///< Yaw, pitch and roll (deg), when the file gave them.
  /// Body orientation at time t (the table turns about its rotary axis).
  Mat3 orientation_at(double t) const;
};

/// A multi-position calibration plan (isu.plan/1).
struct CalibrationPlan {
  std::string name;  ///< The plan's name.
  std::string comment;  ///< A comment the file carries, written back.
  Earth earth;  ///< The laboratory's latitude, gravity and earth rate.
  double clock_hz = 1e6;  ///< frequency-counter time base
  std::vector<PlanPosition> positions;  ///< The positions, in order.
  /// Groups to estimate per kind (empty: every term); e.g. {"bias", "scale_factor", "misalignment"}.
  ///@{
  /// The groups of the gyros' and the accelerometers' terms to estimate.
  std::vector<std::string> estimate_gyro, estimate_accelerometer;
  ///@}
};

/// Parses an isu.plan/1 object strictly; `label` names it in an InputError.
CalibrationPlan parse_calibration_plan(const nlohmann::json& j, const std::string& label);
/// The plan as isu.plan/1, read back by parse_calibration_plan as exactly this plan (every number in
/// the fewest digits that round-trip; each orientation as it was given; a rotary axis the
/// orientation's form does not imply written, for a turning position, as "rotary_axis_body").
nlohmann::json calibration_plan_to_json(const CalibrationPlan& plan);
/// Reads an isu.plan/1 file strictly; an InputError names `field` and the key.
CalibrationPlan load_calibration_plan(const std::string& path, const std::string& field = "plan");

}  // namespace isu
