#include "models/orientation.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/units.h"

namespace isu {
namespace {

// Builds T from the body axes expressed in a reference triad (r1, r2, r3) that is
// itself given in earth components: column j of T is B_j in earth components.
Mat3 from_axes_in_triad(const Mat3& body_in_triad, const Vec3& r1, const Vec3& r2, const Vec3& r3) {
  Mat3 triad;  // columns r1, r2, r3 in earth components
  triad.col(0) = r1;
  triad.col(1) = r2;
  triad.col(2) = r3;
  return triad * body_in_triad;
}

// Case 2 geometry relative to a triad (a1, a2, a3): B1, B2, B3 at equal angles
// from a1, B1 in the a1-a2 plane. Columns are B_j in triad components.
Mat3 equal_angle_axes() {
  const double s3 = 1.0 / std::sqrt(3.0), s6 = 1.0 / std::sqrt(6.0), s2 = 1.0 / std::sqrt(2.0);
  Mat3 b;
  b << s3, s3, s3,  //
      2.0 * s6, -s6, -s6,  //
      0.0, s2, -s2;
  return b;
}

}  // namespace

Orientation nominal_case(int case_number, double latitude_rad) {
  const Vec3 U(1, 0, 0), E(0, 1, 0), N(0, 0, 1);
  const Vec3 W(std::sin(latitude_rad), 0.0, std::cos(latitude_rad));
  Orientation o;
  o.name = "case" + std::to_string(case_number);
  Mat3& T = o.T_earth_from_body;
  switch (case_number) {
    case 1:  // B1 east, B2 north, B3 up
      T.col(0) = E;
      T.col(1) = N;
      T.col(2) = U;
      break;
    case 2:
      T = from_axes_in_triad(equal_angle_axes(), U, E, N);
      break;
    case 3:  // B1 east, B3 along W, B2 = B3 x B1
      T.col(0) = E;
      T.col(2) = W;
      T.col(1) = W.cross(E);
      break;
    case 4:
      T = from_axes_in_triad(equal_angle_axes(), W, E, W.cross(E));
      break;
    default:
      throw InputError("orientation", "unknown case " + std::to_string(case_number) +
                                          "; allowed: case1, case2, case3, case4 or a JSON file");
  }
  return o;
}

std::string rotation_defect(const Mat3& T) {
  if (!T.allFinite()) return "the matrix has a non-finite element; allowed: a rotation";
  const double defect = (T * T.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (defect > kRotationTolerance)
    return "the matrix is not orthonormal: the largest element of T*Tt - I is " + format_number(defect, 3) +
           "; allowed at most 1e-6 (give T to at least 7 significant digits)";
  const double det = T.determinant();
  if (det < 0.0) return "the matrix has determinant " + format_number(det) + ": a left-handed body frame; allowed: a rotation (determinant +1)";
  return "";
}

Orientation orientation_from_matrix(const Mat3& T, const std::string& name, const std::string& field) {
  if (const std::string why = rotation_defect(T); !why.empty()) throw InputError(field, why);
  return Orientation{name, T};
}

Mat3 matrix_from_quaternion(double w, double x, double y, double z, const std::string& field) {
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  if (!std::isfinite(n) || std::abs(n - 1.0) > 1e-6)
    throw InputError(field, "quaternion norm is " + format_number(n) + "; allowed: a unit quaternion (norm 1 within 1e-6)");
  return Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
}

Mat3 matrix_from_yaw_pitch_roll(double yaw_rad, double pitch_rad, double roll_rad) {
  Mat3 uen_from_ned;
  uen_from_ned << 0, 0, -1,  // U = -D
      0, 1, 0,                // E
      1, 0, 0;                // N
  const Mat3 ned_from_body = (Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()) *
                              Eigen::AngleAxisd(pitch_rad, Vec3::UnitY()) *
                              Eigen::AngleAxisd(roll_rad, Vec3::UnitX()))
                                 .toRotationMatrix();
  return uen_from_ned * ned_from_body;
}

Orientation parse_orientation_argument(const std::string& argument, double latitude_rad, const std::string& field) {
  for (int c = 1; c <= 4; ++c)
    if (argument == "case" + std::to_string(c)) return nominal_case(c, latitude_rad);
  if (argument.rfind("ypr=", 0) == 0) {
    // Inline yaw, pitch and roll (the file's yaw_pitch_roll_deg): "ypr=0,0,90deg", each in degrees
    // unless it carries its own angle unit, within ten turns.
    std::vector<double> v;
    std::size_t start = 4;
    for (;;) {
      const auto c = argument.find(',', start);
      const std::string item = argument.substr(start, c == std::string::npos ? std::string::npos : c - start);
      double x = 0.0;
      if (const auto bare = parse_decimal(item)) x = *bare * unit::kDeg;
      else if (decimal_prefix_length(item) > 0) x = parse_quantity(item, dim::kAngle, field, "deg, rad, arcsec");
      else throw InputError(field, "\"" + excerpt(argument) + "\": \"" + excerpt(item) + "\" is not an angle; allowed: ypr=YAW,PITCH,ROLL in degrees, e.g. ypr=0,0,90deg");
      if (!(std::abs(x) <= 3600.0 * unit::kDeg)) throw InputError(field, "\"" + excerpt(argument) + "\": " + excerpt(item) + "; allowed: within ten turns (3600 deg)");
      v.push_back(x);
      if (c == std::string::npos) break;
      start = c + 1;
    }
    if (v.size() != 3) throw InputError(field, "\"" + excerpt(argument) + "\" has " + std::to_string(v.size()) + " angles; allowed: ypr=YAW,PITCH,ROLL, three angles");
    return Orientation{argument, matrix_from_yaw_pitch_roll(v[0], v[1], v[2])};
  }
  const std::string file_label = argument;
  // Not a case and no such file: say what is allowed, not only "cannot open file".
  if (std::error_code ec; !std::filesystem::exists(argument, ec)) {
    const std::string guess = did_you_mean(argument, {"case1", "case2", "case3", "case4", "all"});
    throw InputError(field, "\"" + excerpt(argument) + "\" is neither an orientation case nor a file" +
                                (guess.empty() ? "" : " (did you mean \"" + excerpt(guess) + "\"?)") +
                                "; allowed: case1, case2, case3, case4, all, ypr=YAW,PITCH,ROLL (degrees), or an orientation "
                                "file (JSON with T, yaw_pitch_roll_deg or quaternion)");
  }
  const nlohmann::json j = read_json_file(argument, field);
  const JsonObject obj(j, file_label);
  obj.allow_only({"name", "T", "yaw_pitch_roll_deg", "quaternion", "comment"});
  const std::string name = obj.has("name") ? obj.get_string("name") : argument;
  const int given = int(obj.has("T")) + int(obj.has("yaw_pitch_roll_deg")) + int(obj.has("quaternion"));
  if (given != 1)
    throw InputError(file_label, "give exactly one of \"T\", \"yaw_pitch_roll_deg\" or \"quaternion\" (found " +
                                     std::to_string(given) + ")");
  if (obj.has("T")) {
    const Mat3 T = obj.get_matrix3("T");
    return orientation_from_matrix(T, name, obj.path("T"));
  }
  if (obj.has("yaw_pitch_roll_deg")) {
    // Ten turns either way: 1e308 degrees would lose every digit of the angle in its sine and cosine.
    const auto v = obj.get_number_array("yaw_pitch_roll_deg", 3, -3600.0, 3600.0, "deg");
    return Orientation{name, matrix_from_yaw_pitch_roll(v[0] * unit::kDeg, v[1] * unit::kDeg, v[2] * unit::kDeg)};
  }
  const auto q = obj.get_number_array("quaternion", 4, -1e6, 1e6);
  return Orientation{name, matrix_from_quaternion(q[0], q[1], q[2], q[3], obj.path("quaternion"))};
}

std::vector<Orientation> parse_orientation_arguments(const std::vector<std::string>& words, double latitude_rad,
                                                     const std::string& field) {
  std::vector<std::string> names = words;
  if (names.empty() || (names.size() == 1 && names[0] == "all")) names = {"case1", "case2", "case3", "case4"};
  std::vector<Orientation> out;
  for (const auto& n : names) out.push_back(parse_orientation_argument(n, latitude_rad, field));
  return out;
}

std::string orientation_description(const Orientation& o) {
  // Each earth axis in body components is a row of T: named as a body axis where it is one.
  auto axis = [&](int row) {
    const Vec3 v = o.T_earth_from_body.row(row).transpose();
    for (int j = 0; j < 3; ++j)
      if (std::abs(std::abs(v[j]) - 1.0) < 1e-9) return std::string(v[j] < 0 ? "-B" : "B") + std::to_string(j + 1);
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f) in B1, B2, B3", v[0], v[1], v[2]);
    return std::string(buf);
  };
  return "up " + axis(0) + ", north " + axis(2);
}

}  // namespace isu
