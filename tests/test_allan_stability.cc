// Allan deviations as frequency-stability laboratories compute them (issue 30): the NIST SP 1065
// 1000-point test set against its tabulated deviations; the edf of Greenhall's algorithm and the
// exact discrete edf against each other and against a Monte Carlo; the noise identification; the
// coverage of the intervals for each power law.
#include <cmath>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include "imu_log/allan.h"
#include "imu_log/allan_deviations.h"
#include "imu_log/allan_edf.h"
#include "models/input_error.h"
#include "tests/cli_run.h"

namespace {

using namespace isu;

// NIST SP 1065 (Riley 2008) section 12.1: n_{i+1} = 16807 n_i mod 2147483647 from 1234567890, each
// divided by 2147483647: 1000 fractional-frequency values at tau0 = 1 s.
Eigen::VectorXd nbs14_1000() {
  Eigen::VectorXd y(1000);
  std::uint64_t n = 1234567890;
  for (int i = 0; i < 1000; ++i) {
    y[i] = double(n) / 2147483647.0;
    n = (16807 * n) % 2147483647;
  }
  return y;
}

// A unit discrete power law of the rate: white phase (alpha 2: y the differences of white x), white
// rate (0), random-walk rate (-2: y a random walk of unit steps).
Eigen::VectorXd power_law(int alpha, std::size_t n, std::mt19937_64& g) {
  std::normal_distribution<double> nd;
  Eigen::VectorXd y = Eigen::VectorXd::Zero(Eigen::Index(n));
  double walk = 0.0, prev = nd(g);
  for (std::size_t i = 0; i < n; ++i) {
    const double w = nd(g);
    y[Eigen::Index(i)] = alpha == 0 ? w : alpha == -2 ? (walk += w) : w - prev;
    prev = w;
  }
  return y;
}

TEST(AllanStability, TheNistTestSetsDeviationsAreTheTabulatedOnes) {
  const Eigen::VectorXd y = nbs14_1000();
  EXPECT_NEAR(y[1], 395529916.0 / 2147483647.0, 1e-15);  // the first numbers the handbook gives
  const std::vector<double> x = phase_of_rate(y, 1.0);
  // SP 1065 Table 31 (tau = 1, 10, 100 s): overlapping Allan, modified Allan, overlapping Hadamard,
  // total (doubly reflected TOTVAR).
  const struct {
    Deviation d;
    double at[3];
  } table[] = {{Deviation::kOverlappingAllan, {2.922319e-01, 9.159953e-02, 3.241343e-02}},
               {Deviation::kModifiedAllan, {2.922319e-01, 6.172376e-02, 2.170921e-02}},
               {Deviation::kOverlappingHadamard, {2.943883e-01, 9.581083e-02, 3.237638e-02}},
               {Deviation::kTotal, {2.922319e-01, 9.134743e-02, 3.406530e-02}}};
  for (const auto& row : table) {
    int k = 0;
    for (const std::size_t m : {1, 10, 100}) {
      const double dev = std::sqrt(deviation_variance(x, m, 1.0, row.d));
      EXPECT_NEAR(dev, row.at[k], 1e-6 * row.at[k]) << deviation_name(row.d) << " m " << m;
      ++k;
    }
  }
}

TEST(AllanStability, TheExactDiscreteEdfIsTheMonteCarlosAndMeetsGreenhallsAtLargeM) {
  std::mt19937_64 g(3);
  const std::size_t n = 1000;
  for (const int alpha : {2, 0, -2})
    for (const Deviation dev : {Deviation::kOverlappingAllan, Deviation::kModifiedAllan, Deviation::kOverlappingHadamard})
      for (const std::size_t m : {1, 4, 16}) {
        const int R = 3000;
        double s1 = 0.0, s2 = 0.0;
        for (int r = 0; r < R; ++r) {
          const Eigen::VectorXd y = power_law(alpha, n, g);
          const double v = deviation_variance(phase_of_rate(y, 1.0), m, 1.0, dev);
          s1 += v, s2 += v * v;
        }
        const double mean = s1 / R, mc_edf = 2.0 * mean * mean / (s2 / R - mean * mean);
        const double exact = *discrete_edf(dev, alpha, m, n + 1);
        // The Monte Carlo's own edf estimate scatters by about sqrt(2 / R) x 2 = 5 %.
        EXPECT_NEAR(mc_edf / exact, 1.0, 0.09) << deviation_name(dev) << " alpha " << alpha << " m " << m;
        // And its expectation is the unit power law's variance (the truth of the coverage test).
        EXPECT_NEAR(mean / *unit_power_law_variance(dev, alpha, m), 1.0, 0.05) << deviation_name(dev) << " alpha " << alpha << " m " << m;
      }
  // Where the sampling no longer matters, Greenhall's continuous-time edf and the exact one agree.
  for (const int alpha : {2, 0, -2})
    for (const std::size_t m : {128, 256}) {
      const std::size_t N = 100001;
      EXPECT_NEAR(greenhall_edf(alpha, 2, m, N, true, false) / *discrete_edf(Deviation::kOverlappingAllan, alpha, m, N), 1.0, 0.05)
          << "oadev alpha " << alpha << " m " << m;
      EXPECT_NEAR(greenhall_edf(alpha, 2, m, N, true, true) / *discrete_edf(Deviation::kModifiedAllan, alpha, m, N), 1.0, 0.05)
          << "mdev alpha " << alpha << " m " << m;
      EXPECT_NEAR(greenhall_edf(alpha, 3, m, N, true, false) / *discrete_edf(Deviation::kOverlappingHadamard, alpha, m, N), 1.0, 0.05)
          << "ohdev alpha " << alpha << " m " << m;
    }
}

TEST(AllanStability, GreenhallsTablesContinueItsSumsAcrossTheirSwitch) {
  // Each case switches from the basic sum (J <= 100) to the paper's table fits (r > d + 1): the
  // edf per unit of N / m stays within 5 % across the switch, for every alpha and both d (the tables
  // are the paper's three-digit fits of the sums' large-m limit; at m = 33 the sum still differs
  // from it by up to 4 %: a coding error would be tens of per cent).
  const std::size_t N = 1000001;
  for (const int d : {2, 3})
    for (int alpha = 2; alpha >= -4; --alpha) {
      if (!(alpha + 2 * d > 1)) continue;
      for (const bool modified : {false, true}) {
        const std::size_t below = 100 / (d + 1);  // J = (d + 1) m: the last m of the sums
        const double e0 = greenhall_edf(alpha, d, below, N, true, modified) * double(below);
        const double e1 = greenhall_edf(alpha, d, below + 1, N, true, modified) * double(below + 1);
        EXPECT_NEAR(e1 / e0, 1.0, 0.05) << "alpha " << alpha << " d " << d << (modified ? " modified" : "");
      }
    }
}

TEST(AllanStability, TheNoiseTypeIsIdentifiedAtEachTau) {
  std::mt19937_64 g(5);
  const std::size_t n = 20000;
  for (const int alpha : {2, 0, -2}) {
    int right = 0, total = 0;
    for (int r = 0; r < 20; ++r) {
      const Eigen::VectorXd y = power_law(alpha, n, g);
      for (const std::size_t m : {1, 8, 64, 512}) {  // lag-1 acf down to 39 averages, B1 below
        right += identify_noise(y, m, 2).alpha == alpha;
        ++total;
      }
    }
    EXPECT_GE(right, int(0.9 * total)) << "alpha " << alpha;
  }
}

// Flicker rate noise (bias instability) by Kasdin and Walter's discrete fractional filter: the
// lag-1 acf of a few dozen averages confuses it with its neighbours; R(n) from every sample tells it.
TEST(AllanStability, FlickerRateNoiseIsIdentifiedByItsRatio) {
  std::mt19937_64 g(13);
  std::normal_distribution<double> nd;
  const int n = 1000;
  std::vector<double> h(static_cast<std::size_t>(n), 1.0);
  for (int k = 1; k < n; ++k) h[std::size_t(k)] = h[std::size_t(k - 1)] * (k - 1 + 0.5) / k;
  int right = 0, total = 0;
  for (int r = 0; r < 20; ++r) {
    std::vector<double> w(static_cast<std::size_t>(n));
    for (auto& v : w) v = nd(g);
    Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k <= i; ++k) y[i] += h[std::size_t(k)] * w[std::size_t(i - k)];
    for (const std::size_t m : {1, 2, 4, 8, 16})
      for (const int d : {2, 3}) {
        right += identify_noise(y, m, d).alpha == -1;
        ++total;
      }
  }
  EXPECT_GE(right, int(0.9 * total)) << right << " of " << total;
}

#if !defined(__SANITIZE_ADDRESS__)
TEST(AllanStability, TheIntervalsCoverTheTrueDeviationAsOftenAsTheySay) {
  // One sigma (68.3 %) intervals from the whole pipeline (noise identified, its edf), 2000
  // realisations of 1000 samples of each power law: each interval covers the true deviation in
  // 68.3 % +- 2.5 % of them, for every deviation at every tau with at least 30 averages (beyond,
  // the noise type of a dozen averages is often wrong, and the interval with it).
  std::mt19937_64 g(11);
  const std::size_t n = 1000;
  const int R = 2000;
  for (const int alpha : {2, 0, -2})
    for (const Deviation dev : {Deviation::kOverlappingAllan, Deviation::kModifiedAllan, Deviation::kOverlappingHadamard}) {
      std::vector<int> covered(16, 0);
      std::vector<std::size_t> ms;
      for (int r = 0; r < R; ++r) {
        const Eigen::VectorXd y = power_law(alpha, n, g);
        const auto pts = allan_deviation(y, 1.0, dev, TauSet::kOctave, 0.683);
        ms.clear();
        for (std::size_t k = 0; k < pts.size() && k < covered.size(); ++k) {
          const double truth = std::sqrt(*unit_power_law_variance(dev, alpha, pts[k].m));
          covered[k] += pts[k].low <= truth && truth <= pts[k].high;
          ms.push_back(pts[k].m);
        }
      }
      for (std::size_t k = 0; k < ms.size(); ++k) {
        if (n / ms[k] < 30) continue;
        EXPECT_NEAR(double(covered[k]) / R, 0.683, 0.025) << deviation_name(dev) << " alpha " << alpha << " m " << ms[k];
      }
    }
}
#endif

// The command line: every deviation, each tau set, the confidence; the JSON carries each point's
// noise type and edf; bad values named.
TEST(CliAllanStability, EveryDeviationAtEachTauSetWithItsNoiseTypeAndInterval) {
  const std::string log = isu_test::temp("white-" + std::to_string(::getpid()) + ".txt");
  {
    std::mt19937_64 g(9);
    const Eigen::VectorXd w = power_law(0, 6000, g);
    std::ofstream out(log);
    out.precision(10);
    for (int i = 0; i < 6000; ++i)
      out << 0.01 * i << " " << 1e-3 * w[i] << " " << 2e-3 * w[(i + 7) % 6000] << " " << 3e-3 * w[(i + 13) % 6000] << " " << 0.01 * w[(i + 17) % 6000]
          << " " << 0.02 * w[(i + 19) % 6000] << " " << 9.8 + 0.03 * w[(i + 23) % 6000] << "\n";
  }
  const std::string out = isu_test::temp("white-allan-" + std::to_string(::getpid()) + ".json");
  const auto r = isu_test::run("allan --log " + log + " --deviation oadev,mdev,ohdev,totdev --taus decade --confidence 95% --out " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* d : {"oadev (decade tau; 95 % interval", "mdev (decade", "ohdev (decade", "totdev (decade"})
    EXPECT_NE(r.out.find(d), std::string::npos) << d << "\n" << r.out;
  const auto j = nlohmann::json::parse(isu_test::read(out));
  const auto& gx = j["channels"][0];
  for (const char* d : {"oadev", "mdev", "ohdev", "totdev"}) {
    ASSERT_TRUE(gx["deviations"].contains(d)) << d;
    const auto& pts = gx["deviations"][d];
    ASSERT_GE(pts.size(), 6u) << d;  // 1, 2, 4, 10, 20, 40, ... up to 1500
    EXPECT_EQ(pts[3]["m"], 10);
    for (const auto& p : pts) {
      EXPECT_LE(p["low"].get<double>(), p["deviation"].get<double>());
      EXPECT_GE(p["high"].get<double>(), p["deviation"].get<double>());
      EXPECT_GE(p["edf"].get<double>(), 1.0);
    }
    EXPECT_EQ(pts[0]["alpha"], 0) << d;  // white rate noise
  }
  EXPECT_NE(j["conventions"]["interval"].get<std::string>().find("95 %"), std::string::npos);
  for (const auto& [args, field] : std::vector<std::pair<std::string, std::string>>{{"--deviation adev", "--deviation"},
                                                                                     {"--deviation oadev,oadev", "--deviation"},
                                                                                     {"--taus weekly", "--taus"},
                                                                                     {"--confidence 1.5", "--confidence"},
                                                                                     {"--confidence 0", "--confidence"}}) {
    const auto b = isu_test::run("allan --log " + log + " " + args);
    EXPECT_EQ(b.status, 2) << args << "\n" << b.out;
    EXPECT_NE(b.out.find(field), std::string::npos) << args << "\n" << b.out;
    EXPECT_NE(b.out.find("allowed"), std::string::npos) << args << "\n" << b.out;
  }
}

// On the real Xsens log: the whole log moves and is refused, naming its spans; its first 50 s are
// still; a term those 50 s cannot resolve is said so and left out of the spec; the fitted noise goes
// out as Kalibr's imu.yaml and comes back through import-noise.
TEST(CliAllanStability, AMovingLogIsRefusedAndAShortOneSaysWhatItCannotResolve) {
  const std::string dir = ISU_XSENS_DIR;
  const std::string log = " --log-gyro " + dir + "/xsens_gyro.txt --log-accel " + dir + "/xsens_acc.txt --log-format "
                          "time=s,gyro=rate:counts,accelerometer=acceleration:counts";
  const auto moving = isu_test::run("allan" + log);
  EXPECT_EQ(moving.status, 2) << moving.out;
  EXPECT_NE(moving.out.find("moves from 51.55 s to 55.71 s"), std::string::npos) << moving.out;
  EXPECT_NE(moving.out.find("--start"), std::string::npos) << moving.out;
  EXPECT_NE(moving.out.find("--allow-motion"), std::string::npos) << moving.out;
  EXPECT_EQ(isu_test::run("allan" + log + " --allow-motion --quiet").status, 0);

  const std::string pid = std::to_string(::getpid());
  const std::string cal = isu_test::temp("xsens-cal-" + pid + ".json"), out = isu_test::temp("xsens-allan-" + pid + ".json"),
                    spec = isu_test::temp("xsens-noise-" + pid + ".json"), yaml = isu_test::temp("xsens-imu-" + pid + ".yaml"),
                    back = isu_test::temp("xsens-back-" + pid + ".json");
  ASSERT_EQ(isu_test::run("calibrate" + log + " --gravity 9.81744m/s^2 --quiet --out " + cal).status, 0);
  const auto r = isu_test::run("allan" + log + " --end 50 --calibration " + cal + " --out " + out + " --spec-out " + spec + " --yaml-out " + yaml);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(isu_test::read(out));
  const auto s = nlohmann::json::parse(isu_test::read(spec));
  int unresolved = 0;
  for (std::size_t c = 0; c < j["channels"].size(); ++c) {
    const auto& bi = j["channels"][c]["terms"]["bias_instability"];
    if (bi["fitted"].get<bool>() && !bi["resolved"].get<bool>()) {
      ++unresolved;
      EXPECT_NE(bi["note"].get<std::string>().find("not resolved"), std::string::npos) << bi.dump();
      EXPECT_NE(r.out.find(j["channels"][c]["channel"].get<std::string>() + " bias_instability: not resolved"), std::string::npos) << r.out;
    }
  }
  EXPECT_GT(unresolved, 0) << "50 s resolve every bias instability?";
  EXPECT_NE(s.dump().find("random_walk"), std::string::npos);
  // The YAML: Kalibr's keys, and back through import-noise to the channels' rms random walk.
  const std::string y = isu_test::read(yaml);
  for (const char* key : {"gyroscope_noise_density:", "gyroscope_random_walk:", "accelerometer_noise_density:", "accelerometer_random_walk:",
                          "update_rate: 100"})
    EXPECT_NE(y.find(key), std::string::npos) << key << "\n" << y;
  ASSERT_EQ(isu_test::run("import-noise " + yaml + " --out " + back + " --quiet").status, 0);
  const auto b = nlohmann::json::parse(isu_test::read(back));
  double sum = 0.0;
  for (int c = 0; c < 3; ++c) sum += std::pow(j["channels"][c]["terms"]["random_walk"]["value"].get<double>(), 2);
  const double arw_deg_sqrt_h = std::sqrt(sum / 3.0) * 180.0 / M_PI * 60.0;
  EXPECT_NEAR(std::stod(b["gyro"]["datasheet"]["angle_random_walk"].get<std::string>()), arw_deg_sqrt_h, 1e-5 * arw_deg_sqrt_h);
}

// The chart: an SVG with each channel's band, data and fit, the slope guides and the read-offs, in
// deg/h and ug; without gnuplot, --plot is refused by name.
TEST(CliAllanStability, ThePlotIsAnSvgWithBandsGuidesAndReadOffs) {
  const std::string dir = ISU_XSENS_DIR;
  const std::string log = " --log-gyro " + dir + "/xsens_gyro.txt --log-accel " + dir + "/xsens_acc.txt --log-format "
                          "time=s,gyro=rate:counts,accelerometer=acceleration:counts --end 50";
  const std::string pid = std::to_string(::getpid());
  const std::string cal = isu_test::temp("xsens-plot-cal-" + pid + ".json"), svg = isu_test::temp("xsens-allan-" + pid + ".svg");
  ASSERT_EQ(isu_test::run("calibrate" + log.substr(0, log.find(" --end")) + " --gravity 9.81744m/s^2 --quiet --out " + cal).status, 0);
  const auto r = isu_test::run("allan" + log + " --calibration " + cal + " --plot " + svg + " --quiet");
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string text = isu_test::read(svg);
  EXPECT_NE(text.find("<svg"), std::string::npos);
  for (const char* s : {"gx 68.3 % interval", "gx (data)", "gx (fitted IEEE terms)", "slope -1/2: random walk", "Allan deviation (deg/h)",
                        "Allan deviation (ug)", "N (gx) at 1 s"})
    EXPECT_NE(text.find(s), std::string::npos) << s;
  const auto none = isu_test::run_with_env("PATH=/nonexistent", "allan" + log + " --calibration " + cal + " --plot " + svg + "-2");
  EXPECT_EQ(none.status, 2) << none.out;
  EXPECT_NE(none.out.find("--plot: gnuplot was not found"), std::string::npos) << none.out;
}

TEST(AllanStability, EveryTauOfALongLogIsRefusedBeforeItTakesHours) {
  EXPECT_EQ(averaging_factors(40000, TauSet::kAll, Deviation::kOverlappingAllan).size(), 10000u);
  try {
    averaging_factors(360000, TauSet::kAll, Deviation::kOverlappingAllan);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--taus"), std::string::npos) << m;
    EXPECT_NE(m.find("at most 10000"), std::string::npos) << m;
  }
  EXPECT_LT(averaging_factors(360000, TauSet::kDense, Deviation::kOverlappingAllan).size(), 200u);
}

}  // namespace
