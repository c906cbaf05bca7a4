#include "models/test_table.h"

namespace isu {

Mat3 rotation_about(const Vec3& axis_earth, double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, axis_earth.normalized()).toRotationMatrix();
}

namespace {
const Vec3 kU(1, 0, 0), kE(0, 1, 0), kN(0, 0, 1);
Mat3 inner_part(const TableAngles& a, const Mat3& T_mount) {
  return rotation_about(kE, a.outer_rad) * rotation_about(kN, a.inner_rad) * T_mount;
}
}  // namespace

Mat3 table_orientation(const TableAngles& a, const Mat3& T_mount) {
  return rotation_about(kN, a.trunnion_rad) * rotation_about(kU, a.rotary_rad) * inner_part(a, T_mount);
}

Vec3 rotary_axis_body(const TableAngles& a, const Mat3& T_mount) { return inner_part(a, T_mount).transpose() * kU; }

}  // namespace isu
