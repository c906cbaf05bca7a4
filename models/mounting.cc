#include "models/mounting.h"

#include <cmath>
#include <sstream>

#include "models/input_error.h"

namespace isu {

Mounting source_mounting() {
  const Vec3 b1 = Vec3::UnitX(), b2 = Vec3::UnitY(), b3 = Vec3::UnitZ();
  Mounting m;
  m.gyro[0] = {b1, b2, b3};
  m.gyro[1] = {b2, b3, b1};
  m.gyro[2] = {b3, b2, -b1};  // right-handed: B3 x B2 = -B1 (docs/mounting.md)
  m.accel[0] = {b1, b2, b3};
  m.accel[1] = {b2, b1, b3};
  m.accel[2] = {b3, b1, b2};
  return m;
}

namespace {
void check_triad(const Vec3& a, const Vec3& b, const Vec3& c, const std::string& field) {
  const double defect = std::max({std::abs(a.norm() - 1), std::abs(b.norm() - 1), std::abs(c.norm() - 1),
                                  std::abs(a.dot(b)), std::abs(a.dot(c)), std::abs(b.dot(c))});
  if (!(defect <= 1e-6)) {
    std::ostringstream os;
    os << "the axes are not orthonormal (largest defect " << defect << "); allowed: unit vectors at right angles within 1e-6";
    throw InputError(field, os.str());
  }
}
}  // namespace

void validate(const Mounting& m, const std::string& field) {
  Mat3 g, a;
  for (int k = 0; k < 3; ++k) {
    const auto& ga = m.gyro[std::size_t(k)];
    check_triad(ga.input, ga.spin, ga.output, join_field(field, "gyro.instruments[" + std::to_string(k) + "].mounting"));
    // A gyro's output axis is the gimbal's, along input x spin (the gyroscopic torque of a rate about
    // the input axis on a rotor spinning along the spin axis); the other sign is a left-handed triad,
    // which would silently flip the sign of every output-axis coefficient.
    if (ga.input.cross(ga.spin).dot(ga.output) < 0.0)
      throw InputError(join_field(field, "gyro.instruments[" + std::to_string(k) + "].mounting"),
                       "a left-handed triad: input x spin = -output; allowed: a right-handed one, output = input x spin "
                       "(negate \"output\", and the sign of the output-axis nominals and correlations with it; the source's gyro 3 is "
                       "input B3, spin B2, output -B1)");
    const auto& aa = m.accel[std::size_t(k)];
    check_triad(aa.input, aa.cross1, aa.cross2, join_field(field, "accelerometer.instruments[" + std::to_string(k) + "].mounting"));
    g.row(k) = ga.input.transpose();
    a.row(k) = aa.input.transpose();
  }
  if (std::abs(g.determinant()) < 1e-3)
    throw InputError(join_field(field, "gyro"), "the three gyro input axes are (nearly) coplanar: det = " +
                                          std::to_string(g.determinant()) + "; allowed: |det| >= 1e-3");
  if (std::abs(a.determinant()) < 1e-3)
    throw InputError(join_field(field, "accelerometer"), "the three accelerometer input axes are (nearly) coplanar: det = " +
                                                   std::to_string(a.determinant()) + "; allowed: |det| >= 1e-3");
}

}  // namespace isu
