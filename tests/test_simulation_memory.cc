// The memory a simulate run is refused on (issue 31): the estimate it is held to before it starts
// must bound what it really holds, not a thirteenth of it.
#include <fstream>

#include <sys/resource.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "models/json_fields.h"
#include "simulate/sim_config.h"
#include "tests/cli_run.h"

namespace {

#if !defined(__SANITIZE_ADDRESS__)  // the sanitizer's shadow memory is no measure of isu's own
TEST(SimulationMemory, TheEstimateBoundsTheResidentSizeWithinThreeTimes) {
  nlohmann::json j = isu::read_json_file(std::string(ISU_SOURCE_DIR) + "/cases/simulate/table5-1.json", "preset");
  j["trials"] = 100;
  j["runs"][0]["steps"] = 20000;
  j["runs"][0]["estimators"] = {"A", "C"};
  j["runs"][0]["orientations"] = {"case1"};
  j["runs"][0]["windows"] = nlohmann::json::array({{{"K", 1}, {"dt", "1 min"}}});
  const std::string config = isu_test::temp("sim-memory-" + std::to_string(::getpid()) + ".json");
  const std::string out = isu_test::temp("sim-memory-out-" + std::to_string(::getpid()) + ".json");
  std::ofstream(config) << j.dump();
  const auto r = isu_test::run("simulate --config " + config + " --out " + out + " --quiet");
  ASSERT_EQ(r.status, 0) << r.out;
  rusage u{};
  ASSERT_EQ(getrusage(RUSAGE_CHILDREN, &u), 0);
  const double resident = double(u.ru_maxrss) * 1024.0;  // the largest descendant's, in bytes
  const isu::SimEstimate e = isu::estimate_simulation(isu::parse_sim_config(j, "config"), 100);
  EXPECT_GE(e.memory_bytes, resident) << "estimate " << e.memory_bytes / 1048576 << " MiB, resident " << resident / 1048576 << " MiB";
  EXPECT_LE(e.memory_bytes, 3.0 * resident) << "estimate " << e.memory_bytes / 1048576 << " MiB, resident " << resident / 1048576 << " MiB";
}
#endif

}  // namespace
