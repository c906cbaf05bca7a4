#pragma once
/// \file
/// The trajectory isu navigate linearises about (`--trajectory FILE`): the vehicle's position and the
/// body's attitude sampled in time, built kinematically from legs or read as recorded.
///
/// Legs (isu.trajectory/1, JSON):
///   {"schema": "isu.trajectory/1", "heading": "90 deg",
///    "legs": [{"duration": "2 min", "speed": "50 m/s"}, {"duration": "1 min", "turn_rate": "3 deg/s"},
///             {"duration": "5 min", "climb_rate": "5 m/s"}, {"duration": "3 min", "speed": "0 m/s", "heading": "0 deg"}]}
/// `heading` (top level): the direction of travel at the start (default 0, north). Each leg: `duration`
/// (required); `speed` (the ground speed at the leg's end, reached at a constant acceleration over the
/// leg; default: unchanged); `turn_rate` or `heading` (the heading at the leg's end, the shorter way;
/// default: no turn); `climb_rate` (the vertical speed at the leg's end, up positive, reached linearly;
/// default: unchanged). The body keeps its mounting in the vehicle: its attitude is the alignment's
/// turned about the vertical by the heading's change (level flight, no bank).
///
/// Recorded (text): a row per sample, time (s), latitude and longitude (deg), altitude (m), roll,
/// pitch and yaw (deg, aerospace Z-Y-X of B1 forward, B3 down, models/orientation.h), whitespace- or
/// comma-separated, '#' comments, an optional header line; times strictly increasing, the first at 0.
/// The first sample's attitude is the alignment's orientation and its position the alignment site.
#include <string>
#include <vector>

#include "models/earth.h"

namespace isu {

/// The vehicle and the body at one time.
struct TrajectorySample {
  double t_s = 0.0;            ///< from the start of navigation (s)
  double latitude_rad = 0.0;   ///< geodetic latitude
  double longitude_rad = 0.0;  ///< longitude
  double height_m = 0.0;       ///< height above the ellipsoid
  Mat3 C_ned_from_body = Mat3::Identity();  ///< the body's attitude
};

/// A trajectory: its samples and where it came from.
struct Trajectory {
  std::vector<TrajectorySample> samples;  ///< at least two, times strictly increasing from 0
  std::string source;                     ///< the file, for messages and the output
  bool recorded = false;                  ///< read as recorded (its first attitude is the orientation)
};

/// The trajectory in `path`: legs (a JSON file) from the site at `latitude_rad` with the body at
/// `C0_ned_from_body`, sampled every `step_s`; or a recorded table. InputError naming `field` and the
/// key or line otherwise.
Trajectory load_trajectory(const std::string& path, const std::string& field, double latitude_rad, const Mat3& C0_ned_from_body,
                           double step_s);

/// One leg of a kinematic trajectory, in SI.
struct TrajectoryLeg {
  double duration_s = 0.0;    ///< above 0
  double end_speed_m_s = 0.0;   ///< ground speed at the leg's end
  double turn_rate_rad_s = 0.0; ///< heading rate over the leg
  double end_climb_rate_m_s = 0.0;  ///< vertical speed (up) at the leg's end
};

/// The samples of `legs` from the site at `latitude_rad` (longitude 0, height 0), travel heading
/// `heading_rad` at the start, the body at `C0_ned_from_body`, every `step_s` and at each leg's end.
Trajectory trajectory_from_legs(const std::vector<TrajectoryLeg>& legs, double latitude_rad, double heading_rad,
                                const Mat3& C0_ned_from_body, double step_s);

}  // namespace isu
