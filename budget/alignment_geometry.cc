#include "budget/alignment_geometry.h"

#include <cmath>
#include <sstream>

#include "models/input_error.h"
#include "models/units.h"

namespace isu {
namespace {
// Azimuth with the Chart 4-1 convention: a horizontal direction P = sin(a) E - cos(a) N.
double source_azimuth(const Vec3& v_earth) { return std::atan2(v_earth[1], -v_earth[2]); }
}  // namespace

AlignmentGeometry make_alignment_geometry(Method method, const Mat3& T_true, const Earth& earth,
                                          const AlignmentAids& aids, const Vec3& mirror1_body,
                                          const Vec3& mirror2_body) {
  AlignmentGeometry geo;
  geo.method = method;
  geo.earth = earth;
  geo.aids = aids;
  geo.T_true = T_true;
  geo.g_body = T_true.transpose() * earth.gravity_earth();
  geo.w_body = T_true.transpose() * earth.earth_rate_earth();
  geo.mirror1_body = mirror1_body;
  geo.mirror2_body = mirror2_body;
  const Vec3 m1_earth = T_true * mirror1_body, m2_earth = T_true * mirror2_body;
  switch (method) {
    case Method::kLevel: {
      const double horizontal = std::hypot(m1_earth[1], m1_earth[2]);
      if (horizontal < 1e-3) {
        std::ostringstream os;
        os << "level alignment is singular in this orientation: mirror 1 (body " << mirror1_body.transpose()
           << ") is within " << std::asin(horizontal) / unit::kDeg
           << " deg of the vertical, so its azimuth does not fix the heading; choose another mirror normal (\"mirrors\": {\"M1\": ...}) or orientation";
        throw GeometryError(os.str());
      }
      geo.alpha_rad = source_azimuth(m1_earth);
      break;
    }
    case Method::kGyrocompass: {
      if (std::cos(earth.latitude_rad) < 1e-3)
        throw GeometryError("gyrocompass alignment is singular at latitude " +
                            format_number(earth.latitude_rad / unit::kDeg) +
                            " deg: earth rate is (nearly) parallel to the vertical, so east is undefined; allowed: |latitude| < 89.94 deg");
      break;
    }
    case Method::kMirror: {
      if (mirror1_body.cross(mirror2_body).norm() < 1e-3)
        throw GeometryError("mirror alignment is singular: the two mirror normals are (nearly) parallel");
      geo.mirror_angles << source_azimuth(m1_earth), std::acos(std::clamp(m1_earth[0], -1.0, 1.0)),
          source_azimuth(m2_earth), std::acos(std::clamp(m2_earth[0], -1.0, 1.0));
      break;
    }
  }
  return geo;
}

std::vector<std::string> alignment_input_names(Method method) {
  if (method == Method::kMirror) return {"alpha1", "theta1", "alpha2", "theta2"};
  return {"d(g.B1)/g", "d(g.B2)/g", "d(g.B3)/g", "d(w.B1)/w", "d(w.B2)/w", "d(w.B3)/w"};
}

Mat3 computed_alignment(const AlignmentGeometry& geo, const Eigen::VectorXd& x, double dalpha) {
  Eigen::VectorXd padded = Eigen::VectorXd::Zero(6);
  padded.head(x.size()) = x;
  return perturbed_alignment<double>(geo, padded.data(), dalpha);
}

}  // namespace isu
