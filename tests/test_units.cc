#include <gtest/gtest.h>

#include "models/input_error.h"
#include "models/units.h"

namespace isu {
namespace {

TEST(Units, ConvertsTheSourcesQuantitiesToSI) {
  EXPECT_NEAR(parse_quantity("0.1 deg/h", dim::kAngularRate, "f", ""), 0.1 * unit::kDeg / 3600.0, 1e-20);
  EXPECT_NEAR(parse_quantity("6.7e-6 g", dim::kAcceleration, "f", ""), 6.7e-6 * 9.80665, 1e-18);
  EXPECT_NEAR(parse_quantity("12 arcsec/pulse", dim::kAnglePerPulse, "f", ""), 12.0 * unit::kArcsec, 1e-18);
  EXPECT_NEAR(parse_quantity("254 pulses/s/g", dim::kPulsePerSecondPerAccel, "f", ""), 254.0 / 9.80665, 1e-12);
  EXPECT_NEAR(parse_quantity("0.15 deg/h/g", dim::kRatePerAccel, "f", ""), 0.15 * unit::kDegPerHour / 9.80665, 1e-20);
  EXPECT_NEAR(parse_quantity("0.04 deg/h/g^2", dim::kRatePerAccel2, "f", ""),
              0.04 * unit::kDegPerHour / (9.80665 * 9.80665), 1e-22);
  EXPECT_NEAR(parse_quantity("0.9e-6 g/g^2", dim::kPerAccel, "f", ""), 0.9e-6 / 9.80665, 1e-20);
  EXPECT_NEAR(parse_quantity("1/(deg/h)", dim::kPerRate, "f", ""), 1.0 / unit::kDegPerHour, 1e-6);
  EXPECT_DOUBLE_EQ(parse_quantity("100 ppm", dim::kNone, "f", ""), 1e-4);
  EXPECT_DOUBLE_EQ(parse_quantity("1e-4", dim::kNone, "f", ""), 1e-4);
  EXPECT_NEAR(parse_quantity("0.01deg/h", dim::kAngularRate, "f", ""), 0.01 * unit::kDegPerHour, 1e-22);
  EXPECT_NEAR(parse_quantity("5 ug", dim::kAcceleration, "f", ""), 5e-6 * 9.80665, 1e-20);
}

TEST(Units, ZeroNeedsNoUnitButOtherNumbersDo) {
  EXPECT_EQ(parse_quantity("0", dim::kAcceleration, "accelerometer.bias", "g"), 0.0);
  try {
    parse_quantity("0.1", dim::kAngularRate, "gyro.one_sigma.bias", "deg/h");
    FAIL() << "a bare number for a rate must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gyro.one_sigma.bias"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("no unit"), std::string::npos);
  }
}

TEST(Units, WrongDimensionAndUnknownUnitNameTheFieldAndValue) {
  try {
    parse_quantity("0.1 g", dim::kAngularRate, "gyro.one_sigma.bias", "deg/h");
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("gyro.one_sigma.bias"), std::string::npos);
    EXPECT_NE(m.find("0.1 g"), std::string::npos);
    EXPECT_NE(m.find("an angular rate"), std::string::npos);
  }
  EXPECT_THROW(parse_quantity("3 furlongs", dim::kAngle, "f", ""), InputError);
  EXPECT_THROW(parse_quantity("deg/h", dim::kAngularRate, "f", ""), InputError);
  EXPECT_THROW(parse_quantity("1 deg/", dim::kAngle, "f", ""), InputError);
  EXPECT_THROW(parse_quantity("nan deg", dim::kAngle, "f", ""), InputError);
}

// The fuzzer's third finding: a power too long for an int escaped std::stoi as std::out_of_range.
TEST(Units, PowersAreBoundedAndNamed) {
  EXPECT_NEAR(parse_quantity("1 m/s^2", dim::kAcceleration, "f", ""), 1.0, 1e-15);
  for (const char* text : {"0.1 deg^66666666666h", "1 deg^-99999999999", "1 deg^10", "1 deg^+123",
                           "1 ((((deg^9)^9)^9)^9)", "1 km^9 km^9 km^9 km^9"}) {
    try {
      parse_quantity(text, dim::kAngularRate, "gyro.bias", "deg/h");
      FAIL() << text << " must be refused";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("gyro.bias"), std::string::npos) << m;
      EXPECT_NE(m.find("cannot read the unit"), std::string::npos) << m;
    }
  }
}

// The fourth: parentheses nested thousands deep overflowed the stack of the recursive parser.
std::string repeated(const std::string& piece, int times) {
  std::string r;
  for (int i = 0; i < times; ++i) r += piece;
  return r;
}

TEST(Units, NestingIsBoundedAndNamed) {
  EXPECT_NEAR(parse_quantity("1 ((((deg))))/((h))", dim::kAngularRate, "f", ""), unit::kDegPerHour, 1e-20);
  for (const std::string& text : {"1 " + repeated("(", 100000) + "deg",
                                  "1 " + repeated("(", 50000) + "deg" + repeated(")", 50000),
                                  "1 " + repeated("sqrt(", 40000) + "h", "1 " + repeated("\xE2\x88\x9A", 40000) + "h"}) {
    try {
      parse_quantity(text, dim::kAngularRate, "gyro.bias", "deg/h");
      FAIL() << "deep nesting must be refused";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("nested deeper than 32"), std::string::npos) << std::string(e.what()).substr(0, 200);
    }
  }
}

}  // namespace
}  // namespace isu
