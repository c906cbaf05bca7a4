#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "models/input_error.h"
#include "models/instrument_spec.h"
#include "models/json_fields.h"

namespace isu {
namespace {

TEST(InstrumentSpec, DefaultIsChart610) {
  const InstrumentSpec s = default_instrument_spec();
  EXPECT_NEAR(s.one_sigma[gyro_index(0, kGyroBias)], 0.1 * unit::kDegPerHour, 1e-20);
  EXPECT_NEAR(s.one_sigma[gyro_index(2, kGyroComplianceSS)], 0.04 * unit::kDegPerHour / (9.80665 * 9.80665), 1e-22);
  EXPECT_EQ(s.one_sigma[gyro_index(1, kGyroComplianceIO)], 0.0);
  EXPECT_EQ(s.one_sigma[gyro_index(1, kGyroDynamicII)], 0.0);
  EXPECT_NEAR(s.nominal[accel_index(1, kAccelBias)], -0.1 * 9.80665, 1e-15);
  EXPECT_NEAR(s.one_sigma[accel_index(2, kAccelMisalignment2)], 1e-5, 1e-20);
  // No bounds in the default: worst case uses 3 sigma, and says so.
  EXPECT_NEAR(s.effective_bound(gyro_index(0, kGyroBias)), 0.3 * unit::kDegPerHour, 1e-20);
  EXPECT_FALSE(s.defaulted_bounds().empty());
}

TEST(InstrumentSpec, TheShippedCaseFileEqualsTheBuiltInDefault) {
  const InstrumentSpec file = load_instrument_spec(std::string(ISU_SOURCE_DIR) + "/cases/instruments/chart6-10.json");
  const InstrumentSpec def = default_instrument_spec();
  EXPECT_EQ(file.one_sigma, def.one_sigma);
  EXPECT_EQ(file.nominal, def.nominal);
  EXPECT_EQ(file.gyro_pulse_weight_rad, def.gyro_pulse_weight_rad);
  EXPECT_EQ(file.accel_pulses_per_s_per_mps2, def.accel_pulses_per_s_per_mps2);
}

TEST(InstrumentSpec, SetOverridesGroupsFineTermsBoundsAndSingleInstruments) {
  InstrumentSpec s = default_instrument_spec();
  apply_override(s, "gyro.bias=0.01deg/h");
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.one_sigma[gyro_index(k, kGyroBias)], 0.01 * unit::kDegPerHour, 1e-22);
  apply_override(s, "accelerometer.bias=0");
  EXPECT_EQ(s.one_sigma[accel_index(0, kAccelBias)], 0.0);
  apply_override(s, "gyro.unbalance.bound=0.5 deg/h/g");
  EXPECT_NEAR(s.effective_bound(gyro_index(1, kGyroUnbalanceS)), 0.5 * unit::kDegPerHour / 9.80665, 1e-20);
  apply_override(s, "gyro2.compliance_IO=0.02 deg/h/g^2");
  EXPECT_GT(s.one_sigma[gyro_index(1, kGyroComplianceIO)], 0.0);
  EXPECT_EQ(s.one_sigma[gyro_index(0, kGyroComplianceIO)], 0.0);
  apply_override(s, "autocollimator.azimuth=2 arcsec");
  EXPECT_NEAR(s.autocollimator_azimuth_sigma_rad, 2 * unit::kArcsec, 1e-20);
}

TEST(InstrumentSpec, BadOverridesSayWhatIsAllowed) {
  InstrumentSpec s = default_instrument_spec();
  auto message = [&](const std::string& a) {
    try {
      apply_override(s, a);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("gyro.bais=0.1deg/h").find("did you mean \"bias\""), std::string::npos);
  EXPECT_NE(message("gyro.bias=0.1 g").find("expected an angular rate"), std::string::npos);
  EXPECT_NE(message("gyro.bias=-0.1 deg/h").find("must not be negative"), std::string::npos);
  EXPECT_NE(message("gyros.bias=0.1 deg/h").find("did you mean \"gyro\""), std::string::npos);
  EXPECT_NE(message("gyro.bias").find("KIND.TERM=VALUE"), std::string::npos);
}

TEST(InstrumentSpec, CorrelationsAndPerInstrumentValues) {
  nlohmann::json j = nlohmann::json::parse(default_instrument_spec_json());
  j["correlations"] = {{{"a", "gyro1.bias"}, {"b", "gyro2.bias"}, {"rho", 0.5}}};
  j["gyro"]["instruments"] = nlohmann::json::array({nlohmann::json::object(), {{"one_sigma", {{"bias", "0.2 deg/h"}}}}, nlohmann::json::object()});
  const InstrumentSpec s = parse_instrument_spec(j, "spec.json");
  EXPECT_NEAR(s.one_sigma[gyro_index(1, kGyroBias)], 0.2 * unit::kDegPerHour, 1e-20);
  EXPECT_NEAR(s.one_sigma[gyro_index(0, kGyroBias)], 0.1 * unit::kDegPerHour, 1e-20);
  const Eigen::MatrixXd cov = s.coefficient_covariance();
  EXPECT_NEAR(cov(gyro_index(0, kGyroBias), gyro_index(1, kGyroBias)), 0.5 * 0.1 * 0.2 * std::pow(unit::kDegPerHour, 2), 1e-12 * 2.35e-13);
  j["correlations"] = {{{"a", "gyro1.bais"}, {"b", "gyro2.bias"}, {"rho", 0.5}}};
  try {
    parse_instrument_spec(j, "spec.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean \"gyro1.bias\""), std::string::npos) << e.what();
  }
  j["correlations"] = {{{"a", "gyro1.bias"}, {"b", "gyro2.bias"}, {"rho", 1.5}}};
  EXPECT_THROW(parse_instrument_spec(j, "spec.json"), InputError);
}

TEST(InstrumentSpec, StrictJson) {
  auto parse = [](const char* text) { return parse_instrument_spec(nlohmann::json::parse(text), "spec.json"); };
  const char* base = R"({"gyro": {"pulse_weight": "12 arcsec/pulse", "quantization": "1 pulse", %s},
                         "accelerometer": {"pulse_weight": "254 pulses/s/g", "quantization": "2 pulses"}})";
  char buf[512];
  std::snprintf(buf, sizeof buf, base, R"("one_sigma": {"bias": "0.1 deg/h", "unbalanse": "0.1 deg/h/g"})");
  try {
    parse(buf);
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("spec.json: gyro.one_sigma"), std::string::npos) << m;
    EXPECT_NE(m.find("did you mean \"unbalance\""), std::string::npos) << m;
  }
  std::snprintf(buf, sizeof buf, base, R"("instruments": [{"mounting": {"input": [1,0,0], "spin": [0,1,0], "output": [0,0,1]}},
      {"mounting": {"input": [1,0,0], "spin": [0,0,1], "output": [0,-1,0]}}, {}])");
  try {
    parse(buf);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("coplanar"), std::string::npos) << e.what();
  }
  std::snprintf(buf, sizeof buf, base, R"("one_sigma": {"bias": 0.1})");
  EXPECT_THROW(parse(buf), InputError);
  EXPECT_THROW(parse(R"({"gyro": {}})"), InputError);
}

}  // namespace
}  // namespace isu
