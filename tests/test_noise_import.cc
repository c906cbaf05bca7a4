// isu import-noise (issue 29): every base term the YAML does not replace stays, the output keeps
// the base's form (compact stays compact; an expanded base keeps its instruments), each term is in
// the datasheet's unit, what was kept, replaced and added is printed, and a value far outside the
// usual range is remarked on.
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "models/json_fields.h"
#include "models/noise_import.h"
#include "models/noise_yaml.h"
#include "tests/cli_run.h"

namespace {

using namespace isu;
using isu_test::read;
using isu_test::run;
using isu_test::temp;

const std::string kCases = std::string(ISU_SOURCE_DIR) + "/cases/";

std::string yaml_file() {
  const std::string path = temp("imu-" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << "gyroscope_noise_density: 4.36e-5\ngyroscope_random_walk: 2e-6\n"
                         "accelerometer_noise_density: 1.4e-4\naccelerometer_random_walk: 3e-5\nupdate_rate: 200.0\n";
  return path;
}

TEST(NoiseImport, TheBasesOtherTermsStayAndItsCompactFormToo) {
  const nlohmann::json base = read_json_file(kCases + "instruments/tactical-mems.json", "base");
  const NoiseImport r = import_noise(yaml_file(), &base, "tactical-mems.json", std::nullopt);
  const nlohmann::json written = nlohmann::json::parse(r.document);
  // The bias instability the YAML does not have stays, in every instrument.
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(r.spec.noise[std::size_t(k)].bias_instability, 0.5 * 4.84813681109536e-6, 1e-15) << k;
    EXPECT_NEAR(r.spec.noise[std::size_t(k)].random_walk, 4.36e-5, 1e-12) << k;
    EXPECT_NEAR(r.spec.noise[std::size_t(k)].rate_random_walk, 2e-6, 1e-14) << k;
    EXPECT_NEAR(r.spec.noise[std::size_t(k + 3)].random_walk, 1.4e-4, 1e-12) << k;
    EXPECT_NEAR(r.spec.noise[std::size_t(k + 3)].rate_random_walk, 3e-5, 1e-13) << k;
  }
  // The same terms as the spec the YAML gives when read directly into the base.
  const InstrumentSpec direct = spec_from_noise_yaml(yaml_file(), parse_instrument_spec(base, "base"), "yaml");
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(r.spec.noise[std::size_t(k)].random_walk, direct.noise[std::size_t(k)].random_walk, 1e-9 * direct.noise[std::size_t(k)].random_walk);
    EXPECT_NEAR(r.spec.noise[std::size_t(k)].bias_instability, direct.noise[std::size_t(k)].bias_instability, 1e-15);
  }
  // Compact: one datasheet per kind, the base's calibration terms as the base wrote them.
  EXPECT_FALSE(written["gyro"].contains("instruments"));
  EXPECT_EQ(written["gyro"]["datasheet"]["scale_factor"], "300 ppm");
  EXPECT_EQ(written["gyro"]["datasheet"]["bias_instability"], "0.5 deg/h");
  EXPECT_LT(r.document.size(), 2 * base.dump(2).size());
  // One unit per term, the datasheet's.
  EXPECT_EQ(written["accelerometer"]["datasheet"]["velocity_random_walk"], "0.0084 m/s/sqrt(h)");
  EXPECT_EQ(written["accelerometer"]["datasheet"]["acceleration_random_walk"], "183.5489183 ug/sqrt(h)");
  // What happened to each term.
  auto action = [&](const std::string& kind, const std::string& term) {
    for (const auto& t : r.terms)
      if (t.kind == kind && t.term == term) return t.action;
    return std::string("none");
  };
  EXPECT_EQ(action("gyro", "angle_random_walk"), "replaced");
  EXPECT_EQ(action("gyro", "bias_instability"), "kept");
  EXPECT_EQ(action("gyro", "rate_random_walk"), "added");
  EXPECT_EQ(action("accelerometer", "velocity_random_walk"), "replaced");
  // 2e-6 rad/s²/√Hz is 24.75 deg/h/√h: remarked on.
  ASSERT_EQ(r.remarks.size(), 1u);
  EXPECT_NE(r.remarks[0].find("gyro rate_random_walk 24.75177675 deg/h/sqrt(h) is far above"), std::string::npos) << r.remarks[0];
}

TEST(NoiseImport, AnExpandedBaseKeepsItsInstrumentsAndLosesTheReplacedTermFromEach) {
  nlohmann::json base = spec_to_json(default_instrument_spec());  // the expanded form, an instrument each
  ASSERT_TRUE(base["gyro"].contains("instruments"));
  base["gyro"]["instruments"][1]["datasheet"] = {{"angle_random_walk", "0.01 deg/sqrt(h)"}, {"bias_instability", "0.02 deg/h"}};
  const NoiseImport r = import_noise(yaml_file(), &base, "expanded", std::string("renamed"));
  const nlohmann::json written = nlohmann::json::parse(r.document);
  EXPECT_EQ(written["name"], "renamed");
  EXPECT_EQ(written["gyro"]["instruments"].size(), 3u);
  EXPECT_FALSE(written["gyro"]["instruments"][1]["datasheet"].contains("angle_random_walk"));
  EXPECT_EQ(written["gyro"]["instruments"][1]["datasheet"]["bias_instability"], "0.02 deg/h");
  EXPECT_NEAR(r.spec.noise[1].random_walk, 4.36e-5, 1e-12);       // the YAML's, for every gyro
  EXPECT_NEAR(r.spec.noise[1].bias_instability, 0.02 * 4.84813681109536e-6, 1e-15);  // gyro 2's own stays
  EXPECT_EQ(r.spec.noise[0].bias_instability, 0.0);
  EXPECT_EQ(written["gyro"]["instruments"][0]["one_sigma"], base["gyro"]["instruments"][0]["one_sigma"]);
}

TEST(CliNoiseImport, PrintsWhatWasKeptReplacedAndAddedAndRemarks) {
  const std::string out = temp("imported-" + std::to_string(::getpid()) + ".json");
  const auto r = run("import-noise " + yaml_file() + " --base " + kCases + "instruments/tactical-mems.json --out " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("gyro angle_random_walk: replaced 0.1498857592 deg/sqrt(h) (was 0.1 deg/sqrt(h))"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("gyro bias_instability: kept 0.5 deg/h (the YAML has none)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("gyro rate_random_walk: added 24.75177675 deg/h/sqrt(h)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("remark: gyro rate_random_walk"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(read(out));
  EXPECT_EQ(j["gyro"]["datasheet"]["bias_instability"], "0.5 deg/h");
  // It budgets.
  EXPECT_EQ(run("budget --spec " + out + " --dt 5 --orientation case1 --out - --quiet").status, 0);
}

}  // namespace
