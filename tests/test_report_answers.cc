// isu report as a lab engineer sends it (issue 35): a what-if opens with its answers (every part
// of the budget, the time to each target, the contributors, the navigation error) and has no
// appendix unless asked; the alignment-time charts' combined is the budget's own root sum of
// squares; progress lines on standard error, none with --quiet; and nothing isu started outlives
// it, on success, on error and on a signal.
#include <cerrno>
#include <chrono>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "models/units.h"
#include "tests/bad_input_cases.h"
#include "tests/cli_run.h"

namespace {

namespace fs = std::filesystem;
using isu_test::read;
using isu_test::run;
using isu_test::today_utc;

fs::path folder(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("isu-answers-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

const std::string kWhatIf = "report --set gyro.bias=0.01deg/h --dt 10 --target azimuth=1mrad --gnuplot none";

TEST(ReportAnswers, AWhatIfOpensWithItsAnswersAndHasNoAppendixUnlessAsked) {
  const fs::path d = folder("whatif");
  const auto r = run(kWhatIf + " --dir " + d.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("no appendix"), std::string::npos) << r.out;
  const std::string page = read((d / "index.html").string());
  // The title page first: the instrument, the date, isu's version, the command.
  const auto title = page.find("class=\"title-page\"");
  ASSERT_NE(title, std::string::npos);
  for (const std::string& part : {std::string("Chart 6-10"), today_utc(), std::string("isu version"), std::string("isu report --set gyro.bias=0.01deg/h")})
    EXPECT_NE(page.find(part, title), std::string::npos) << part;
  // Then the answers, before the inputs and the charts.
  const auto answers = page.find("id=\"answers\""), inputs = page.find("id=\"inputs\""), charts = page.find("id=\"charts\"");
  ASSERT_NE(answers, std::string::npos);
  EXPECT_LT(title, answers);
  EXPECT_LT(answers, inputs);
  EXPECT_LT(inputs, charts);
  for (const char* part : {"calibration 1&sigma;", "quantization worst case", "quantization 1&sigma;", "noise 1&sigma;", "combined 1&sigma;",
                                  "Time to each target", "azimuth &le; 1mrad", "Largest contributors", "Navigation error", "root sum of squares"})
    EXPECT_NE(page.find(part, answers), std::string::npos) << part;
  // The numbers are the budget's: case 1 gyrocompass's combined and noise totals as budget.json has them.
  const auto budget = nlohmann::json::parse(read((d / "budget.json").string()));
  int checked = 0;
  for (const auto& res : budget["results"])
    for (const char* part : {"combined", "noise"}) {
      const double v = res[part]["total_rotation_arcsec"].get<double>();
      EXPECT_NE(page.find("<td>" + isu::format_number(v, 4) + "</td>", answers), std::string::npos) << part << " " << v;
      ++checked;
    }
  EXPECT_EQ(checked, 16);
  // No appendix: no verification, no Section 5 charts.
  EXPECT_EQ(page.find("id=\"appendix\""), std::string::npos);
  EXPECT_EQ(page.find("id=\"verification\""), std::string::npos);
  EXPECT_FALSE(fs::exists(d / "data/fig5-4.dat"));

  // Asked for, the appendix follows the charts.
  const fs::path v = folder("whatif-appendix");
  const auto rv = run(kWhatIf + " --appendix verification --no-simulation --dir " + v.string());
  ASSERT_EQ(rv.status, 0) << rv.out;
  EXPECT_NE(rv.out.find("verified records in the appendix"), std::string::npos) << rv.out;
  const std::string pv = read((v / "index.html").string());
  const auto appendix = pv.find("id=\"appendix\"");
  ASSERT_NE(appendix, std::string::npos);
  EXPECT_LT(pv.find("id=\"charts\""), appendix);
  EXPECT_NE(pv.find("id=\"verification\"", appendix), std::string::npos);
}

TEST(ReportAnswers, AppendixPaperTrialsAndTargetsAreChecked) {
  const std::string d = " --dir " + folder("bad").string();
  isu_test::expect_one_clear_message({
      {kWhatIf + " --appendix none --trials 5" + d, {"--trials", "--appendix none", "--appendix verification"}},
      {kWhatIf + " --appendix some" + d, {"--appendix", "\"some\"", "verification, none"}},
      {kWhatIf + " --paper letter" + d, {"--paper", "without --pdf"}},
      {kWhatIf + " --pdf --paper a5" + d, {"--paper", "\"a5\"", "a4, letter"}},
      {"report --gnuplot none --target azimuth" + d, {"--target", "azimuth"}},
  });
}

// The alignment-time chart's combined at a data time T is isu budget --dt T's combined one-sigma:
// the parts combine the same way everywhere (root sum of squares, not a plain sum).
TEST(ReportAnswers, TheAlignmentTimeChartsCombinedIsTheBudgetsAtThatTime) {
  const fs::path d = folder("chart");
  ASSERT_EQ(run("report --quiet --set gyro.bias=0.01deg/h --orientation case1 --method gyrocompass --gnuplot none --dir " + d.string()).status, 0);
  std::istringstream data(read((d / "data/alignment-time-case1-gyrocompass.dat").string()));
  std::vector<std::vector<std::pair<double, double>>> series;
  for (std::string line; std::getline(data, line);) {
    if (line.rfind("# series", 0) == 0) series.emplace_back();
    else if (!line.empty() && line[0] != '#' && !series.empty()) {
      std::istringstream row(line);
      double x = 0, y = 0;
      row >> x >> y;
      series.back().emplace_back(x, y);
    }
  }
  ASSERT_EQ(series.size(), 4u);  // quantization, noise, calibration, combined
  for (const std::size_t i : {std::size_t(3), std::size_t(20), std::size_t(35)}) {
    ASSERT_LT(i, series[3].size());
    const double T_min = series[3][i].first;
    char dt[64];
    std::snprintf(dt, sizeof dt, "%.10gmin", T_min);
    const std::string out = (d.string() + "-budget.json");
    ASSERT_EQ(run("budget --quiet --set gyro.bias=0.01deg/h --orientation case1 --method gyrocompass --dt " + std::string(dt) + " --out " + out).status, 0);
    const auto res = nlohmann::json::parse(read(out))["results"][0];
    const double combined = res["combined"]["total_rotation_arcsec"].get<double>();
    EXPECT_NEAR(series[3][i].second, combined, 1e-6 * combined) << "T = " << T_min << " min";
    EXPECT_NEAR(series[1][i].second, res["noise"]["total_rotation_arcsec"].get<double>(), 1e-6 * combined);
    // A root sum of squares: below the plain sum of the parts, above each one-sigma part.
    EXPECT_LT(combined, series[0][i].second + series[1][i].second + series[2][i].second);
    EXPECT_GE(combined, std::max(series[1][i].second, series[2][i].second) * (1 - 1e-9));
  }
}

TEST(ReportAnswers, ProgressGoesToStandardErrorAndQuietSilencesEverything) {
  const fs::path d = folder("progress");
  const auto err = isu_test::run_shell(std::string(ISU_BINARY) + " " + kWhatIf + " --dir " + d.string() + " 2>&1 1>" + d.string() + "-stdout.txt");
  ASSERT_EQ(err.status, 0) << err.out;
  for (const char* stage : {"isu report: budget", "isu report: charts: group 1 of 5", "isu report: page: index.html"})
    EXPECT_NE(err.out.find(stage), std::string::npos) << err.out;
  EXPECT_EQ(read(d.string() + "-stdout.txt").find("isu report: budget"), std::string::npos);  // not on standard output
  const auto quiet = run(kWhatIf + " --quiet --dir " + d.string());
  EXPECT_EQ(quiet.status, 0);
  EXPECT_EQ(quiet.out, "");
}

// A report with a log answers with the log's calibration and its Allan terms, as isu allan
// prints them; a spec with datasheet noise and no pulse output designs its plans with that noise.
TEST(ReportAnswers, ALogsCalibrationAndAllanTermsAndASpecsOwnNoise) {
  const fs::path d = folder("log");
  fs::create_directories(d);
  const std::string x = std::string(ISU_XSENS_DIR) + "/";
  const std::string log = " --log-gyro " + x + "xsens_gyro.txt --log-accel " + x + "xsens_acc.txt --log-format "
                          "time=s,gyro=rate:counts,accelerometer=acceleration:counts";
  const std::string cal = (d / "cal.json").string();
  ASSERT_EQ(run("calibrate --quiet" + log + " --out " + cal).status, 0);
  const auto r = run("report --quiet --gnuplot none --set gyro.bias=0.1deg/h" + log + " --calibration " + cal + " --end 50 --dir " + (d / "r").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string page = read((d / "r/index.html").string());
  const auto answers = page.find("id=\"answers\""), inputs = page.find("id=\"inputs\"");
  const auto calibration = page.find("The log's calibration", answers), allan = page.find("fitted IEEE Std 952 terms", answers);
  EXPECT_LT(calibration, inputs);
  EXPECT_LT(allan, inputs);
  // The gyro x random walk as isu allan prints it.
  const auto a = run("allan" + log + " --calibration " + cal + " --end 50");
  ASSERT_EQ(a.status, 0) << a.out;
  const auto row = a.out.find("\ngx ");
  ASSERT_NE(row, std::string::npos) << a.out;
  const std::string line = a.out.substr(row + 1, a.out.find('\n', row + 1) - row - 1);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(line, m, std::regex(R"re([0-9.]+ \+- [0-9.]+ deg/sqrt\(h\))re"))) << line;
  EXPECT_NE(page.find("<td class=\"l\">gx</td><td>-</td><td>" + m.str() + "</td>", allan), std::string::npos) << m.str();

  const fs::path t = folder("tactical");
  const auto tr = run("report --quiet --gnuplot none --dt 10 --spec " + std::string(ISU_SOURCE_DIR) + "/cases/instruments/tactical-mems.json --dir " +
                      t.string());
  ASSERT_EQ(tr.status, 0) << tr.out;
  const std::string tp = read((t / "index.html").string());
  EXPECT_NE(tp.find("the spec's own noise terms"), std::string::npos);
  // No pulse output: the quantization is "none", as isu budget says, not a zero.
  EXPECT_NE(tp.find("<td>none</td><td>none</td>"), std::string::npos);
}

bool process_exists(pid_t pid) { return ::kill(pid, 0) == 0 || errno != ESRCH; }

// A gnuplot that starts a daemon in a session of its own and then hangs: SIGTERM to isu ends
// isu, gnuplot and the daemon; a gnuplot that fails after starting one leaves nothing either.
TEST(ReportAnswers, NothingIsuStartedOutlivesItOnErrorOrSignal) {
  const fs::path base = folder("children");
  fs::create_directories(base);
  const std::string pidfile = (base / "daemon.pid").string();
  auto fake = [&](const std::string& name, const std::string& then) {
    const std::string path = (base / name).string();
    isu_test::write(path, "#!/bin/sh\nsetsid sh -c 'echo $$ > " + pidfile + "; exec sleep 300' &\nwhile [ ! -s " + pidfile +
                              " ]; do sleep 0.05; done\n" + then + "\n");
    fs::permissions(path, fs::perms::owner_all);
    return path;
  };
  // Error: gnuplot fails; isu exits 2 and the daemon is gone.
  const auto failed = run("report --quiet --set gyro.bias=0.01deg/h --gnuplot " + fake("failing-gnuplot", "exit 1") + " --dir " + (base / "r1").string());
  EXPECT_EQ(failed.status, 2) << failed.out;
  ASSERT_TRUE(fs::exists(pidfile));
  EXPECT_FALSE(process_exists(pid_t(std::stol(read(pidfile)))));
  fs::remove(pidfile);

  // Signal: gnuplot hangs; SIGTERM to isu.
  const std::string hanging = fake("hanging-gnuplot", "exec sleep 300");
  const pid_t isu = ::fork();
  if (isu == 0) {
    const std::string dir = (base / "r2").string();
    ::execl(ISU_BINARY, ISU_BINARY, "report", "--quiet", "--set", "gyro.bias=0.01deg/h", "--gnuplot", hanging.c_str(), "--dir", dir.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  for (int i = 0; i < 2400 && !(fs::exists(pidfile) && fs::file_size(pidfile) > 0); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(25));
  ASSERT_TRUE(fs::exists(pidfile));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ::kill(isu, SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(isu, &status, 0), isu);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << status;
  EXPECT_FALSE(process_exists(pid_t(std::stol(read(pidfile)))));
  EXPECT_FALSE(fs::exists(base / "r2"));  // nothing half-written
}

}  // namespace
