// Every input reader against every kind of bad input (docs/hardening.md): each gets one
// message, on one line, naming the file, the field path, the value and what is allowed, and
// exit status 2 (3 for a geometry that is singular). One TEST per kind of bad input.
#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/bad_input_cases.h"
#include "tests/cli_run.h"

namespace {

using isu_test::read;
using isu_test::run;
using isu_test::temp;
using isu_test::write;
using isu_test::Case;
using isu_test::expect_one_clear_message;
using isu_test::file;

const std::string kSpecHead = R"({"gyro": {"pulse_weight": "12 arcsec/pulse", "quantization": "1 pulse", "one_sigma": {"bias": )";
const std::string kSpecTail = R"(}}, "accelerometer": {"pulse_weight": "254 pulses/s/g", "quantization": "2 pulses"}})";
std::string spec_with_bias(const std::string& bias) { return kSpecHead + bias + kSpecTail; }
const std::string kRun = R"("runs": [{"estimators": ["A"], "windows": [{"K": 5, "dt": "30 s"}]}])";
std::string readings_seed() { return read(std::string(ISU_SOURCE_DIR) + "/fuzz/seeds/readings/small.json"); }

TEST(BadInput, MalformedJson) {
  const std::string bad = "{\"runs\": [";
  expect_one_clear_message({
      {"budget --spec " + file("m_spec.json", bad), {"m_spec.json", "malformed JSON"}},
      {"budget --orientation " + file("m_or.json", bad), {"m_or.json", "malformed JSON"}},
      {"simulate-calibration --out - --plan " + file("m_plan.json", bad), {"m_plan.json", "malformed JSON"}},
      {"calibrate --readings " + file("m_read.json", bad), {"m_read.json", "malformed JSON"}},
      {"caltime --spectra " + file("m_spectra.json", bad), {"m_spectra.json", "malformed JSON"}},
      {"simulate --config " + file("m_sim.json", bad), {"m_sim.json", "malformed JSON"}},
      {"simulate --merge " + file("m_merge.json", bad), {"m_merge.json", "malformed JSON"}},
      // A number beyond a double (found by fuzzing the merge reader).
      {"budget --spec " + file("m_huge.json", R"({"gyro": 1e99999})"), {"m_huge.json", "number overflow", "range of a double"}},
      // Nested 100000 deep: the recursive copy and dump of nlohmann would overflow the stack.
      {"budget --spec " + file("m_deep.json", R"({"gyro": {"one_sigma": {"bias": )" + std::string(100000, '[') +
                                                  std::string(100000, ']') + "}}}"),
       {"m_deep.json", "nested 100003 deep", "at most 64"}},
  });
}

TEST(BadInput, UnknownKeyWithDidYouMean) {
  expect_one_clear_message({
      {"budget --spec " + file("u_spec.json", R"({"gyro": {"pulse_weight": "12 arcsec/pulse", "quantisation": "1 pulse"}})"),
       {"u_spec.json", "quantisation", "did you mean \"quantization\""}},
      {"budget --orientation " + file("u_or.json", R"({"quaternoin": [1, 0, 0, 0]})"), {"u_or.json", "quaternoin", "did you mean \"quaternion\""}},
      {"caltime --spectra " + file("u_spectra.json", R"({"gyro_nosie": {}})"), {"u_spectra.json", "gyro_nosie", "did you mean \"gyro_noise\""}},
      {"simulate --config " + file("u_sim.json", "{" + kRun + R"(, "sensers": {}})"), {"u_sim.json", "sensers", "did you mean \"sensors\""}},
      {"budget --set gyro.bais=1deg/h", {"--set", "bais", "did you mean \"bias\""}},
  });
}

TEST(BadInput, MissingField) {
  expect_one_clear_message({
      {"budget --spec " + file("f_spec.json", R"({"gyro": {}, "accelerometer": {}, "correlations": [{"a": "gyro1.bias", "b": "gyro2.bias"}]})"),
       {"f_spec.json", "correlations[0].rho", "missing"}},
      // A pulse weight is optional (a MEMS part may have none), but a readout quantization needs one.
      {"budget --spec " + file("f_spec2.json", R"({"gyro": {"quantization": "1 pulse"}, "accelerometer": {}})"),
       {"f_spec2.json", "gyro.quantization", "needs a pulse output", "pulse_weight", "resolution"}},
      {"simulate --config " + file("f_sim.json", R"({"runs": [{"estimators": ["A"], "windows": [{"K": 5}]}]})"),
       {"f_sim.json", "runs[0].windows[0].dt", "missing"}},
      {"simulate --config " + file("f_sim2.json", R"({"trials": 5})"), {"f_sim2.json", "runs", "missing"}},
  });
}

TEST(BadInput, WrongType) {
  expect_one_clear_message({
      {"budget --orientation " + file("t_or.json", R"({"yaw_pitch_roll_deg": [0, "x", 0]})"), {"t_or.json", "yaw_pitch_roll_deg", "\"x\""}},
      {"simulate --config " + file("t_sim.json", R"({"runs": [{"estimators": ["A"], "windows": [{"K": "five", "dt": "30 s"}]}]})"),
       {"t_sim.json", "runs[0].windows[0].K", "\"five\"", "whole number"}},
      {"simulate --config " + file("t_sim2.json", R"({"runs": [{"estimators": "A", "windows": [{"K": 5, "dt": "30 s"}]}]})"),
       {"t_sim2.json", "runs[0].estimators", "array"}},
  });
}

TEST(BadInput, UnknownUnit) {
  expect_one_clear_message({
      {"budget --spec " + file("n_spec.json", spec_with_bias("\"1 furlong/h\"")), {"n_spec.json", "gyro.one_sigma.bias", "furlong", "known units"}},
      {"simulate --config " + file("n_sim.json", R"({"runs": [{"estimators": ["A"], "windows": [{"K": 5, "dt": "30 jiffies"}]}]})"),
       {"n_sim.json", "runs[0].windows[0].dt", "jiffies"}},
      {"budget --set 'gyro.bias=0.1 deg^66666666666h'", {"--set", "deg^66666666666h", "between -9 and 9"}},
  });
}

TEST(BadInput, MismatchedUnit) {
  expect_one_clear_message({
      {"budget --spec " + file("d_spec.json", spec_with_bias("\"1e-5 g\"")), {"d_spec.json", "gyro.one_sigma.bias", "1e-5 g", "angular rate"}},
      {"simulate --config " + file("d_sim.json", R"({"runs": [{"estimators": ["A"], "windows": [{"K": 5, "dt": "30 ft"}]}]})"),
       {"d_sim.json", "runs[0].windows[0].dt", "30 ft"}},
      {"budget --set gyro.bias=0.1g", {"--set", "0.1g", "angular rate"}},
  });
}

TEST(BadInput, NegativeSigma) {
  expect_one_clear_message({
      {"budget --spec " + file("s_spec.json", spec_with_bias("\"-1 deg/h\"")), {"s_spec.json", "gyro.one_sigma.bias", "-1 deg/h", "zero or more"}},
      {"budget --set gyro.bias=-1deg/h", {"--set", "-1deg/h", "zero or more"}},
      {"simulate --config " + file("s_sim.json", "{" + kRun + R"(, "laboratory": {"hf_noise": {"rms": "-0.8 arcsec"}}})"),
       {"s_sim.json", "laboratory.hf_noise.rms", "\"-0.8 arcsec\"", "-3.87851e-06 rad", "zero or more"}},
  });
}

TEST(BadInput, NonFiniteValue) {
  expect_one_clear_message({
      {"budget --spec " + file("i_spec.json", spec_with_bias("\"nan deg/h\"")), {"i_spec.json", "gyro.one_sigma.bias", "nan deg/h", "finite"}},
      {"simulate --config " + file("i_sim.json", R"({"runs": [{"estimators": ["A"], "windows": [{"K": 5, "dt": "inf s"}]}]})"),
       {"i_sim.json", "runs[0].windows[0].dt", "inf s", "finite"}},
      {"budget --latitude nan", {"--latitude", "nan", "not a number"}},
  });
}

TEST(BadInput, MatrixNotOrthonormalOrNotAMatrix) {
  expect_one_clear_message({
      {"budget --orientation " + file("o_T.json", R"({"T": [[1,0,0],[0,1,0.01],[0,0,1]]})"), {"o_T.json", "T", "not orthonormal"}},
      {"budget --orientation " + file("o_T2.json", R"({"T": [[1,0,0],[0,1,0]]})"), {"o_T2.json", "T", "3x3"}},
      {"budget --orientation " + file("o_q.json", R"({"quaternion": [1, 0, 0, 0.1]})"), {"o_q.json", "quaternion", "1.00499", "unit quaternion"}},
      {"budget --orientation " + file("o_left.json", R"({"T": [[1,0,0],[0,1,0],[0,0,-1]]})"), {"o_left.json", "T"}},
  });
}

TEST(BadInput, OutOfRangeLatitudeGravityEarthRate) {
  expect_one_clear_message({
      {"budget --latitude 100", {"--latitude", "100", "-90..90"}},
      {"simulate --config " + file("l_sim.json", "{" + kRun + R"(, "earth": {"latitude": "95 deg"}})"), {"l_sim.json", "earth.latitude", "95", "-90..90"}},
      {"budget --gravity 1e-30g", {"--gravity", "9.80665e-30", "0.01 g to 10 g"}},
      {"budget --earth-rate 1e-9deg/h", {"--earth-rate", "1e-09", "0.001 to 10000 deg/h"}},
  });
}

TEST(BadInput, EmptyOrInconsistentReadingsAndPlans) {
  auto readings = nlohmann::json::parse(readings_seed());
  auto empty = readings, short_row = readings, clock = readings;
  empty["positions"] = nlohmann::json::array();
  short_row["positions"][0]["gyro_pulses"] = {1.0, 2.0};
  clock["positions"][0]["clock_counts"] = -5;
  expect_one_clear_message({
      {"calibrate --readings " + file("r_empty.json", empty.dump()), {"r_empty.json", "positions", "one reading per plan position (12), got 0"}},
      {"calibrate --readings " + file("r_short.json", short_row.dump()), {"r_short.json", "positions[0].gyro_pulses", "[1.0,2.0]", "3 numbers"}},
      {"calibrate --readings " + file("r_clock.json", clock.dump()), {"r_clock.json", "positions[0].clock_counts", "-5", "allowed: from 1 to 1e+15"}},
      {"simulate-calibration --out - --plan " + file("p_empty.json", R"({"positions": []})"), {"p_empty.json", "positions", "non-empty"}},
      {"simulate --config " + file("e_sim.json", R"({"runs": []})"), {"e_sim.json", "runs", "non-empty"}},
  });
}

TEST(BadInput, OutOfRangeCountsAndWindows) {
  expect_one_clear_message({
      {"simulate --config " + file("k_sim.json", R"({"runs": [{"estimators": ["A"], "windows": [{"K": 0, "dt": "30 s"}]}]})"),
       {"k_sim.json", "runs[0].windows[0].K", "0", "1 to 1000"}},
      {"simulate --trials 0", {"--trials", "\"0\"", "1 to"}},
      {"simulate --shard 3/2", {"--shard", "3"}},
      {"budget --dt 0", {"--dt", "\"0\"", "from 0.001 to 1e6 minutes"}},
      {"caltime --dt 0", {"--dt", "\"0\"", "from 0.001 to 1e6 minutes"}},
      {"budget --dt 1e-320", {"--dt", "\"1e-320\"", "from 0.001 to 1e6 minutes"}},
      {"report --trials 0", {"--trials", "\"0\"", "1 to 100000"}},
  });
}

TEST(BadInput, MergeInputsThatAreNotWholeShards) {
  // Found by fuzzing the merge reader: shards are checked completely before merging.
  const std::string a = temp("mg1.json");
  ASSERT_EQ(run("simulate --preset table5-4 --trials 2 --shard 1/2 --quiet --out " + a).status, 0);
  auto shard = nlohmann::json::parse(read(a));
  auto no_trials = shard, bad_block = shard, bad_value = shard;
  no_trials["results"][0].erase("per_trial_arcsec");
  bad_block["inputs"]["trial_end"] = 7;
  bad_value["results"][1]["per_trial_arcsec"][0] = -3.0;
  expect_one_clear_message({
      {"simulate --merge " + file("mg_a.json", no_trials.dump()), {"mg_a.json", "results[0].per_trial_arcsec", "missing"}},
      {"simulate --merge " + file("mg_b.json", bad_block.dump()), {"mg_b.json", "inputs", "[0, 7) of 2 trials"}},
      {"simulate --merge " + file("mg_c.json", bad_value.dump()), {"mg_c.json", "results[1].per_trial_arcsec", "-3", ">= 0"}},
  });
}

TEST(BadInput, SingularGeometryIsExitStatusThree) {
  expect_one_clear_message({
      {"budget --latitude 90 --method gyrocompass", {"gyrocompass alignment is singular", "latitude 90"}, 3},
      {"simulate --config " + file("g_sim.json", R"({"earth": {"latitude": "90 deg"}, "runs": [{"estimators": ["D"], "windows": [{"K": 5, "dt": "30 s"}]}]})"),
       {"gyrocompass alignment is singular"}, 3},
  });
}

TEST(BadInput, DuplicateKeys) {
  // nlohmann keeps the last of two equal keys: a second "gyro" object silently replaced the
  // first and the gyrocompass budget fell from 3505" to 4". Every reader refuses it.
  expect_one_clear_message({
      {"budget --spec " + file("d_spec.json", R"({"gyro": {"one_sigma": {"bias": "0.1 deg/h"}}, "gyro": {}})"),
       {"d_spec.json", "(top level)", "duplicate key \"gyro\"", "allowed: each key once"}},
      {"budget --spec " + file("d_spec2.json", R"({"gyro": {"one_sigma": {"bias": "0.1 deg/h", "bias": "1 deg/h"}}})"),
       {"d_spec2.json", "gyro.one_sigma", "duplicate key \"bias\""}},
      {"simulate --config " + file("d_sim.json", R"({"trials": 5, "trials": 6, )" + kRun + "}"), {"d_sim.json", "duplicate key \"trials\""}},
      {"simulate-calibration --out - --plan " + file("d_plan.json", R"({"positions": [{"name": "a", "name": "b"}]})"),
       {"d_plan.json", "positions[]", "duplicate key \"name\""}},
      {"caltime --spectra " + file("d_spectra.json", R"({"comment": "a", "comment": "b"})"), {"d_spectra.json", "duplicate key"}},
      {"budget --orientation " + file("d_or.json", R"({"T": [[1,0,0],[0,1,0],[0,0,1]], "T": [[0,1,0],[1,0,0],[0,0,1]]})"),
       {"d_or.json", "duplicate key \"T\""}},
  });
  // The same key in different objects is no duplicate ("pulse_weight" in both instruments).
  const std::string ok = file("d_ok.json", spec_with_bias(R"("0.1 deg/h", "scale_factor": "1e-5")"));
  EXPECT_EQ(run("budget --quiet --spec " + ok).status, 0) << run("budget --quiet --spec " + ok).out;
}

TEST(BadInput, AnUnknownOrientationListsTheAllowed) {
  expect_one_clear_message({
      {"budget --orientation case5", {"--orientation", "\"case5\" is neither an orientation case nor a file", "did you mean", "allowed: case1, case2, case3, case4, all"}},
      {"budget --orientation /no/such/orientation.json", {"--orientation", "/no/such/orientation.json", "allowed: case1"}},
  });
}

TEST(BadInput, VerifyNeedsRecordsEachWithItsOwnId) {
  namespace fs = std::filesystem;
  const fs::path empty = fs::path(temp("v_empty")), twice = fs::path(temp("v_twice"));
  fs::create_directories(empty);
  fs::create_directories(twice);
  const std::string records = R"({"records": [{"id": "x.1", "chart": "2-1", "quantity": {"kind": "caltime_quantization", "term": "beta2"},
                                  "printed": 1, "tolerance": 1, "status": "known-discrepancy", "reason": "test",
                                  "ours": 2, "ours_tolerance": 0.001}]})";
  write((twice / "a.json").string(), records);
  write((twice / "b.json").string(), records);
  // A quantity is read and checked with its record, before anything is computed: its field named.
  const fs::path bad = fs::path(temp("v_bad_quantity"));
  fs::create_directories(bad);
  const auto record = [](const std::string& quantity) {
    return R"({"records": [{"id": "x.1", "chart": "2-1", "quantity": )" + quantity + R"(, "printed": 1, "tolerance": 1, "status": "reproduces"}]})";
  };
  write((bad / "a.json").string(), record(R"({"kind": "T", "orientation": "case7", "row": 1, "col": 1})"));
  const fs::path kind = fs::path(temp("v_bad_kind"));
  fs::create_directories(kind);
  write((kind / "a.json").string(), record(R"({"kind": "Q"})"));
  const fs::path rule = fs::path(temp("v_bad_rule"));
  fs::create_directories(rule);
  write((rule / "a.json").string(), std::string(R"({"records": [{"id": "x.1", "chart": "5-1", "quantity": {"kind": "caltime_quantization", "term": "beta2"},
                                   "printed": 1, "tolerance": "ten_trial_rms_99", "status": "reproduces"}]})"));
  expect_one_clear_message({
      {"verify --published " + empty.string(), {"--published", "holds no published records", "allowed"}},
      {"verify --published " + twice.string(), {"b.json", "records[0].id", "\"x.1\" is also the id of a.json: records[0]", "every record id once"}},
      {"verify --published " + bad.string(), {"x.1: quantity.orientation", "\"case7\"", "allowed: case1..case4"}},
      {"verify --published " + kind.string(), {"x.1: quantity.kind", "\"Q\"", "allowed: simulation_rms, T,"}},
      {"verify --published " + rule.string(), {"tolerance", "caltime_quantization", "allowed: a number"}},
  });
}

TEST(BadInput, APlanThatObservesNothingIsRefusedNotACrash) {
  // One position, or the same position three times, with --hold-unobservable: every coefficient
  // is held in turn until none is left (a segmentation fault in the observability search once).
  // (Each position has a name of its own: a plan may not give one name twice.)
  auto I = [](const char* n) { return std::string(R"({"name": ")") + n + R"(", "T": [[1,0,0],[0,1,0],[0,0,1]], "data_time": "600 s"})"; };
  for (const auto& [name, positions] :
       std::vector<std::pair<std::string, std::string>>{{"one", I("p")}, {"same", I("p1") + ", " + I("p2") + ", " + I("p3")}}) {
    const std::string plan = file("nothing_" + name + ".json", R"({"schema": "isu.plan/1", "name": ")" + name + R"(", "positions": [)" + positions + "]}");
    const std::string readings = temp("nothing_" + name + "_readings.json");
    ASSERT_EQ(run("simulate-calibration --quiet --plan " + plan + " --out " + readings).status, 0);
    expect_one_clear_message({
        {"calibrate --hold-unobservable --readings " + readings, {"observes none of the coefficients", name}, 3},
        {"calibrate --readings " + readings, {"does not observe", "--hold-unobservable"}, 3},
    });
  }
}

TEST(AtomicWrites, AnInterruptedRunLeavesTheOldFileIntact) {
  // A long simulation killed (SIGKILL) in mid-run: the output file keeps its old contents,
  // because isu writes a temporary file and renames it only when the whole output is ready.
  const std::string out = temp("interrupted.json");
  write(out, "old contents\n");
  const std::string cmd = "timeout -s KILL 1 " + std::string(ISU_BINARY) + " simulate --preset fig5-3 --trials 1000000 --quiet --out " + out;
  const int st = std::system(cmd.c_str());
  EXPECT_NE(st, 0) << "the run should have been killed";
  EXPECT_EQ(read(out), "old contents\n");
  // And a run that fails on bad input leaves it too.
  EXPECT_EQ(run("simulate --trials 0 --out " + out).status, 2);
  EXPECT_EQ(read(out), "old contents\n");
}

}  // namespace

namespace {
using isu_test::expect_one_clear_message;
using isu_test::file;

TEST(BadInput, ASimulationBeyondItsMemoryOrWorkLimitIsRefusedBeforeItStarts) {
  const std::string huge = file("sim_huge.json", R"({"trials": 100000000, "runs": [{"estimators": ["A", "B"], "steps": 100000,
      "windows": [{"K": 5, "dt": "30 s"}]}]})");
  const std::string tiny_step = file("sim_step.json", R"({"laboratory": {"nongaussian": {"step": "1e-12 s"}},
      "runs": [{"estimators": ["A"], "noise": ["nongaussian"], "windows": [{"K": 5, "dt": "30 s"}]}]})");
  expect_one_clear_message({
      {"simulate --config " + huge, {"SimConfig.trials", "100000000 trials", "MiB", "allowed: at most", "shards"}},
      {"simulate --config " + tiny_step, {"SimConfig.lab.nongaussian.step_s", "1e-12 s", "substeps", "at most 1e+06"}},
  });
}

}  // namespace
