// Issue 15, real laboratory data: the raw log readers, the static detector, and the calibration
// without a rate table on the real Xsens MTi log (tests/data/xsens-mti, with its licence), checked
// against properties: the intervals found, the gravity-magnitude residual against the raw one and
// the measured noise, leave-some-out estimates within their one-sigmas, and the interval order.
#include <cmath>
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "calibration/calibration_solve.h"
#include "calibration/log_readings.h"
#include "calibration/tableless_calibration.h"
#include "models/json_fields.h"
#include "cli_run.h"
#include "imu_log/imu_log.h"
#include "imu_log/static_intervals.h"
#include "models/input_error.h"

namespace isu {
namespace {

const std::string kGyro = std::string(ISU_XSENS_DIR) + "/xsens_gyro.txt", kAccel = std::string(ISU_XSENS_DIR) + "/xsens_acc.txt";
const char* kXsensFormat = "time=s,gyro=rate:counts,accelerometer=acceleration:counts";

const ImuLog& xsens() {
  static const ImuLog log = read_imu_log_pair(kGyro, kAccel, parse_log_format(kXsensFormat, "--log-format"));
  return log;
}

TablelessOptions xsens_options() {
  TablelessOptions o;
  o.gravity_m_s2 = 9.81744;  // given by the log's recorders
  return o;
}

const TablelessResult& xsens_result() {
  static const TablelessResult r = calibrate_without_table(xsens(), xsens_options());
  return r;
}

TEST(LabLog, TheXsensLogReadsAsTwoFilesOfCountsAt100Hz) {
  const ImuLog& log = xsens();
  EXPECT_EQ(log.size(), 51175u);
  EXPECT_NEAR(log.sample_time_s(), 0.01, 1e-4);
  EXPECT_TRUE(log.gyro_counts);
  EXPECT_EQ(log.accel_unit, "counts");
  // About 3.3e4 counts at zero (the README): the first sample, at rest, lies near it on every axis.
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(log.gyro(0, k), 3.25e4, 1.5e3);
    EXPECT_NEAR(log.accel(0, k), 3.3e4, 5e3);
  }
}

TEST(LabLog, MalformedRowsAreRefusedWithTheirLineNumber) {
  const auto refused = [](const std::string& text, std::initializer_list<const char*> words) {
    const std::string path = ::testing::TempDir() + "/bad_log.txt";
    std::ofstream(path) << text;
    try {
      read_imu_log(path, LogFormat{});
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      for (const char* w : words) EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what() << " lacks " << w;
    }
  };
  refused("0 1 2 3 4 5 6\n0.01 1 2 3 4 5 6\n0.02 1 2 x 4 5 6\n", {"line 3", "\"x\"", "not a decimal number"});
  refused("0 1 2 3 4 5 6\n0.01 1 2 3 4 5\n", {"line 2", "6 fields", "allowed: 7"});
  refused("0 1 2 3 4 5 6\n0.01 1 2 3 4 5 6\n0.005 1 2 3 4 5 6\n", {"line 3", "does not increase"});
  refused("# a comment\n0 1 2 3 4 5 6\n0.01 1 2 3 inf 5 6\n", {"line 3", "\"inf\""});
  refused("t gx gy gz ax ay\n0 1 2 3 4 5 6\n", {"line 1", "header names 6 columns"});
  refused("0 1 2 3 4 5 6\n0.01 1 2 3 4 5 1e300\n", {"line 2", "1e300", "out of range"});
}

TEST(LabLog, AHeaderCommasAndIncrementsAreRead) {
  const std::string path = ::testing::TempDir() + "/increments.csv";
  std::ofstream(path) << "time,ax,ay,az,gx,gy,gz\n0,0.1,0,9.8,0.001,0,0\n0.5,0.1,0,9.8,0.002,0,0\n1.0,0.2,0,9.8,0.003,0,0\n";
  const ImuLog log = read_imu_log(path, parse_log_format("time=s,gyro=increment:rad,accelerometer=increment:m/s", "f"));
  ASSERT_EQ(log.size(), 3u);
  // Columns by the header's names; increments over 0.5 s become rates.
  EXPECT_NEAR(log.gyro(1, 0), 0.002 / 0.5, 1e-15);
  EXPECT_NEAR(log.accel(2, 0), 0.2 / 0.5, 1e-15);
  EXPECT_NEAR(log.accel(2, 2), 9.8 / 0.5, 1e-12);
}

TEST(LabLog, TheMovingVarianceMatchesADirectComputation) {
  Eigen::Matrix<double, Eigen::Dynamic, 3> x(200, 3);
  for (int i = 0; i < 200; ++i) x.row(i) << std::sin(0.1 * i), std::cos(0.37 * i) * 3.0, 1e4 + 0.01 * i;
  const std::size_t w = 21;
  const auto fast = moving_variance_norm(x, w);
  for (std::size_t i = 10; i < 190; ++i) {
    Eigen::Vector3d m = x.middleRows(Eigen::Index(i - 10), 21).colwise().mean().transpose(), v = Eigen::Vector3d::Zero();
    for (std::size_t j = i - 10; j <= i + 10; ++j) v += (x.row(Eigen::Index(j)).transpose() - m).cwiseAbs2();
    EXPECT_NEAR(fast[i], (v / 20.0).norm(), 1e-9 * (v / 20.0).norm()) << i;
  }
}

TEST(LabLog, TheMovingVarianceOfASignalShorterThanItsWindowStaysInside) {
  // Found by fuzz_imu_log: a two-sample log read past its end with the minimum window of three.
  Eigen::Matrix<double, Eigen::Dynamic, 3> two(2, 3);
  two << 1, 2, 3, 8, 5, 6;
  const auto v2 = moving_variance_norm(two, 101);
  ASSERT_EQ(v2.size(), 2u);
  // The two samples' variance (n - 1 = 1): (7^2/2, 3^2/2, 3^2/2).
  const double expected = Eigen::Vector3d(24.5, 4.5, 4.5).norm();
  EXPECT_NEAR(v2[0], expected, 1e-12);
  EXPECT_NEAR(v2[1], expected, 1e-12);
  Eigen::Matrix<double, Eigen::Dynamic, 3> one(1, 3);
  one << 1, 2, 3;
  EXPECT_EQ(moving_variance_norm(one, 3), std::vector<double>{0.0});
}

TEST(Tableless, TheXsensIntervalsAreTheInitialRestAndAboutFortyPositions) {
  const auto& d = xsens_result().detection;
  // The README: an initial static interval of about 50 s, then some forty hand-placed positions.
  ASSERT_GE(d.intervals.size(), 30u);
  EXPECT_LE(d.intervals.size(), 45u);
  EXPECT_EQ(d.intervals.front().begin, 0u);
  EXPECT_GT(d.intervals.front().t_end_s - d.intervals.front().t_begin_s, 40.0);
  for (std::size_t k = 1; k < d.intervals.size(); ++k) {
    EXPECT_GE(d.intervals[k].begin, d.intervals[k - 1].end) << "intervals overlap";
    EXPECT_GE(d.intervals[k].t_end_s - d.intervals[k].t_begin_s, 2.0 - 0.011) << k;
  }
  for (const auto& r : d.rejected) EXPECT_FALSE(r.reason.empty());
}

TEST(Tableless, TheGravityResidualFallsFarBelowTheRawOneToTheLevelOfTheNoise) {
  const auto& r = xsens_result();
  EXPECT_LT(r.gravity_rms_after, r.gravity_rms_before / 20.0);
  // The per-sample noise of |a| in the intervals is far above the residual of the averages ...
  EXPECT_LT(r.gravity_rms_after, r.sample_noise_m_s2);
  // ... and the residual is of the order of the averages' own noise (white noise over sqrt(samples)):
  // within a factor 5 either way (the MEMS noise is not white, and 9 parameters absorb some).
  double noise = 0.0;
  for (const auto& e : r.residuals) noise += e.noise_m_s2 * e.noise_m_s2;
  noise = std::sqrt(noise / double(r.residuals.size()));
  EXPECT_LT(r.gravity_rms_after, 5.0 * noise);
  EXPECT_GT(r.gravity_rms_after, 0.2 * noise);
  // Every calibrated scale is near the README's rough counts-to-units factors.
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(r.accel.estimate[3 + k], 2.4e-3, 0.2e-3);
    EXPECT_NEAR(r.gyro.estimate[6 + k], 2.1e-4, 0.2e-4);
  }
}

TEST(Tableless, LeavingIntervalsOutGivesEstimatesWithinTheirOneSigmas) {
  const auto& full = xsens_result();
  for (std::size_t offset : {1u, 2u}) {
    StaticDetection d = full.detection;
    std::vector<StaticInterval> kept;
    for (std::size_t k = 0; k < d.intervals.size(); ++k)
      if (k == 0 || k % 5 != offset) kept.push_back(d.intervals[k]);  // drop every fifth, keep the rest
    d.intervals = kept;
    const TablelessResult sub = calibrate_from_intervals(xsens(), d, xsens_options());
    for (const auto* pair : {&full.accel, &full.gyro}) {
      const TriadCalibration& a = *pair;
      const TriadCalibration& b = pair == &full.accel ? sub.accel : sub.gyro;
      for (Eigen::Index i = 0; i < a.estimate.size(); ++i) {
        // The subset's estimate differs from the full one by less than 3 of the subset's one-sigmas.
        EXPECT_LT(std::abs(b.estimate[i] - a.estimate[i]), 3.0 * b.one_sigma[i]) << a.names[std::size_t(i)] << " offset " << offset;
      }
    }
  }
}

TEST(Tableless, ReversingTheIntervalOrderChangesNothingBeyondRoundOff) {
  const auto& full = xsens_result();
  StaticDetection d = full.detection;
  std::reverse(d.intervals.begin(), d.intervals.end());  // motions integrated backwards in time
  const TablelessResult rev = calibrate_from_intervals(xsens(), d, xsens_options());
  for (const auto* pair : {&full.accel, &full.gyro}) {
    const TriadCalibration& a = *pair;
    const TriadCalibration& b = pair == &full.accel ? rev.accel : rev.gyro;
    for (Eigen::Index i = 0; i < a.estimate.size(); ++i)
      EXPECT_LT(std::abs(b.estimate[i] - a.estimate[i]), 1e-3 * a.one_sigma[i] + 1e-12 * std::abs(a.estimate[i])) << a.names[std::size_t(i)];
  }
}

TEST(Tableless, TheCommandLineCalibratesTheXsensLogInOneStep) {
  const std::string out = isu_test::temp("xsens_calibration.json");
  const auto r = isu_test::run("calibrate --log-gyro " + kGyro + " --log-accel " + kAccel + " --log-format " + kXsensFormat +
                               " --gravity 9.81744m/s^2 --out " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("static intervals:"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(isu_test::read(out));
  EXPECT_EQ(j["schema"], "isu.calibration/1");
  for (const char* triad : {"accelerometer", "gyro"}) {
    const auto& t = j["triads"][triad];
    EXPECT_EQ(t["bias"].size(), 3u);
    EXPECT_EQ(t["matrix"].size(), 3u);
    EXPECT_FALSE(t["frame"].get<std::string>().empty());
  }
  EXPECT_EQ(j["triads"]["accelerometer"]["matrix_unit"], "m/s^2 per counts");
  EXPECT_EQ(j["parameters"].size(), 21u);
  EXPECT_GT(j["detection"]["intervals"].size(), 29u);
}

TEST(Tableless, TheAllanDeviationOfTheXsensRestBecomesANoiseSpecForTheBudget) {
  const std::string cal = isu_test::temp("xsens_cal_for_allan.json"), allan = isu_test::temp("xsens_allan.json"),
                    spec = isu_test::temp("xsens_allan_spec.json"), spectra = isu_test::temp("xsens_allan_spectra.json");
  const std::string log = " --log-gyro " + kGyro + " --log-accel " + kAccel + " --log-format " + kXsensFormat;
  std::remove(spec.c_str());  // from an earlier run of the suite
  ASSERT_EQ(isu_test::run("calibrate" + log + " --gravity 9.81744m/s^2 --quiet --out " + cal).status, 0);
  // In counts, without the calibration, there are no units for a spec: refused, nothing written.
  const auto counts = isu_test::run("allan" + log + " --end 50 --spec-out " + spec);
  EXPECT_EQ(counts.status, 2) << counts.out;
  EXPECT_NE(counts.out.find("--calibration"), std::string::npos) << counts.out;
  EXPECT_FALSE(std::ifstream(spec).good());
  const auto r = isu_test::run("allan" + log + " --end 50 --calibration " + cal + " --out " + allan + " --spec-out " + spec +
                               " --spectra-out " + spectra);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("deg/sqrt(h)"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(isu_test::read(allan));
  ASSERT_EQ(j["channels"].size(), 6u);
  for (const auto& c : j["channels"]) {
    EXPECT_TRUE(c["terms"]["random_walk"]["fitted"].get<bool>()) << c.dump();
    // A MEMS gyro's white noise over 50 s at rest: between 0.1 and 10 deg/sqrt(h) (rad/sqrt(s) in the JSON).
    if (c["channel"].get<std::string>()[0] == 'g') {
      const double n = c["terms"]["random_walk"]["value"].get<double>() / (M_PI / 180.0) * 60.0;
      EXPECT_GT(n, 0.1);
      EXPECT_LT(n, 10.0);
    }
  }
  const auto b = isu_test::run("budget --spec " + spec + " --dt 5 --orientation case1");
  EXPECT_EQ(b.status, 0) << b.out;
  const auto c = isu_test::run("caltime --spectra " + spectra + " --dt 1,10");
  EXPECT_EQ(c.status, 0) << c.out;
  // The report draws the deviations with their fits when given the log.
  const std::string dir = isu_test::temp("allan_report");
  const auto rep = isu_test::run("report --dir " + dir + " --no-simulation --gnuplot none --quiet" + log + " --end 50 --calibration " + cal);
  ASSERT_EQ(rep.status, 0) << rep.out;
  const std::string data = isu_test::read(dir + "/data/allan-gyro.dat");
  EXPECT_NE(data.find("gx (data)"), std::string::npos) << data.substr(0, 200);
  EXPECT_NE(data.find("gz (fitted IEEE terms)"), std::string::npos);
  EXPECT_NE(isu_test::read(dir + "/index.html").find("Allan deviation from the log"), std::string::npos);
}

// The rate-table path: a log simulated from the 24-position plan, reduced to readings and solved,
// lands on the truth within the covariance (the normalised estimation error squared of the 60
// coefficients averages 60), as the counter path does.
TEST(RateTableLog, ASimulatedLogCalibratesToTheTruthWithinTheCovariance) {
  const std::string plan_path = std::string(ISU_SOURCE_DIR) + "/cases/plans/standard-24-with-rotations.json";
  const CalibrationPlan plan = load_calibration_plan(plan_path);
  const int datasets = 16;
  double sum = 0.0;
  int estimated = 0;
  for (int d = 0; d < datasets; ++d) {
    LogSimulationOptions o;
    o.seed = 500 + std::uint64_t(d);
    o.sample_rate_hz = 50.0;
    const Eigen::VectorXd truth = example_truth();
    const ImuLog log = simulate_log(plan, default_instrument_spec(), truth, o);
    const LogReadings lr = readings_from_log(log, plan, default_instrument_spec(), StaticOptions{});
    ASSERT_EQ(lr.readings.positions.size(), 24u);
    SolveOptions so;
    so.quantization = false;
    const CalibrationResult res = calibrate(lr.readings, so);
    const Eigen::VectorXd e = res.estimate - truth;
    const Eigen::VectorXd s = res.one_sigma;
    std::vector<int> idx;
    for (int i = 0; i < int(s.size()); ++i)
      if (!res.held[std::size_t(i)] && s[i] > 0.0) idx.push_back(i);
    estimated = int(idx.size());
    Eigen::VectorXd z(estimated);
    Eigen::MatrixXd corr(estimated, estimated);
    for (int a = 0; a < estimated; ++a) {
      z[a] = e[idx[std::size_t(a)]] / s[idx[std::size_t(a)]];
      for (int b = 0; b < estimated; ++b)
        corr(a, b) = res.covariance(idx[std::size_t(a)], idx[std::size_t(b)]) / (s[idx[std::size_t(a)]] * s[idx[std::size_t(b)]]);
    }
    sum += z.dot(corr.ldlt().solve(z));
  }
  const double mean = sum / datasets, sigma = std::sqrt(2.0 * estimated / datasets);
  std::printf("rate-table log: normalised estimation error squared %.2f over %d logs (expected %d +- %.2f)\n", mean, datasets, estimated, sigma);
  EXPECT_NEAR(mean, double(estimated), 4.0 * sigma);
}

TEST(RateTableLog, TheCommandLineSimulatesALogAndCalibratesItWithThePlan) {
  const std::string plan = std::string(ISU_SOURCE_DIR) + "/cases/plans/small-bias-scale-misalignment.json";
  const std::string log = isu_test::temp("table_log.txt"), out = isu_test::temp("table_log_cal.json");
  const auto sim = isu_test::run("simulate-calibration --plan " + plan + " --noise source --log-rate 50 --log-out " + log);
  ASSERT_EQ(sim.status, 0) << sim.out;
  const std::string format = " --log-format time=s,gyro=increment:counts,accelerometer=increment:counts";
  const auto cal = isu_test::run("calibrate --log " + log + format + " --plan " + plan + " --out " + out);
  ASSERT_EQ(cal.status, 0) << cal.out;
  const auto j = nlohmann::json::parse(isu_test::read(out));
  EXPECT_EQ(j["log"]["windows"].size(), 12u);  // every position of the small plan found in the log
  // Another plan's order: the first position whose gravity does not match is named.
  const std::string other = std::string(ISU_SOURCE_DIR) + "/cases/plans/standard-24-with-rotations.json";
  const auto bad = isu_test::run("calibrate --log " + log + format + " --plan " + other);
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("plan position"), std::string::npos) << bad.out;
}

}  // namespace
}  // namespace isu
