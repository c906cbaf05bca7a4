// isu report end to end: every chart is a valid SVG and PNG of sensible size, the page
// references only files that exist (and nothing on the network), the report without gnuplot
// still writes the data and scripts and says so, and (ISU_BROWSER_TESTS) the page renders in
// headless Chromium to a screenshot that is not blank.
#include <unistd.h>

#include <filesystem>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli_run.h"
#include "tests/png_image.h"

namespace {

namespace fs = std::filesystem;
using isu_test::read;
using isu_test::run;

// One report per test process (CTest runs each test in its own process, in parallel, so the
// folder carries the process id); it takes a couple of seconds.
const fs::path& default_report() {
  static const fs::path dir = [] {
    const fs::path d = fs::path(::testing::TempDir()) / ("isu-report-" + std::to_string(::getpid()));
    fs::remove_all(d);
    const auto r = run("report --trials 12 --dir " + d.string());
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("the page: " + (d / "index.html").string()), std::string::npos) << r.out;
    return d;
  }();
  return dir;
}

std::vector<std::string> chart_names(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir / "charts"))
    if (e.path().extension() == ".gp") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(Report, EveryChartIsAValidSvgAndPngOfSensibleSize) {
  const fs::path& dir = default_report();
  const auto names = chart_names(dir);
  // Figures 2-1..2-6, 8 alignment-time charts, 8 breakdowns, Figures 5-3 (2), 5-4, 5-5..5-12, 5-13, Table 5.
  EXPECT_EQ(names.size(), 6u + 8u + 8u + 2u + 1u + 8u + 1u + 1u);
  for (const auto& n : names) {
    const std::string svg = read((dir / "charts" / (n + ".svg")).string());
    EXPECT_GT(svg.size(), 5000u) << n;
    EXPECT_NE(svg.find("<svg"), std::string::npos) << n;
    EXPECT_NE(svg.find("</svg>"), std::string::npos) << n;
    const auto png = isu_test::read_png((dir / "charts" / (n + ".png")).string());
    ASSERT_TRUE(png.valid) << n << ": " << png.error;
    EXPECT_EQ(png.width, 900u) << n;
    EXPECT_EQ(png.height, 620u) << n;
    EXPECT_GT(png.distinct_colours(), 8u) << n << ": a blank chart";
    EXPECT_TRUE(fs::exists(dir / "data" / (n + ".dat"))) << n;
  }
}

TEST(Report, ChartsHaveTitlesAxesAndLegendsAndTheSourcesPointsWhereItGivesThem) {
  const fs::path& dir = default_report();
  for (const auto& n : chart_names(dir)) {
    const std::string gp = read((dir / "charts" / (n + ".gp")).string());
    for (const char* k : {"set title '", "set xlabel '", "set ylabel '", "set terminal svg", "set terminal pngcairo"})
      EXPECT_NE(gp.find(k), std::string::npos) << n << " lacks " << k;
    const bool bars = gp.find("with boxes") != std::string::npos;
    if (!bars) {
      EXPECT_NE(gp.find(" title '"), std::string::npos) << n << ": no legend entries";
    }
    EXPECT_NE(gp.find("("), std::string::npos) << n << ": no unit in the axis labels";
  }
  for (const char* n : {"alignment-time-case1-gyrocompass", "alignment-time-case1-level", "fig5-3-case1", "fig5-4", "fig5-13"})
    EXPECT_NE(read((dir / "charts" / (std::string(n) + ".gp")).string()).find("with points"), std::string::npos) << n;
  EXPECT_NE(read((dir / "charts/alignment-time-case1-level.gp").string()).find("set logscale x"), std::string::npos);
}

TEST(Report, ThePageReferencesOnlyFilesThatExistAndNothingOnTheNetwork) {
  const fs::path& dir = default_report();
  const std::string page = read((dir / "index.html").string());
  for (const char* part : {"Inputs", "Alignment error budget", "Verification against the source", "case4", "gyrocompass",
                           "t5_1_I_K1_dt600s_A_q2", "known-discrepancy"})
    EXPECT_NE(page.find(part), std::string::npos) << part;
  EXPECT_EQ(page.find("http://"), std::string::npos);
  EXPECT_EQ(page.find("https://"), std::string::npos);
  // Every src="..." and href="..." that is not an anchor (#...).
  int refs = 0;
  for (const std::string attr : {"src=\"", "href=\""})
    for (std::size_t at = page.find(attr); at != std::string::npos; at = page.find(attr, at + 1)) {
      const std::size_t begin = at + attr.size(), end = page.find('"', begin);
      const std::string target = page.substr(begin, end - begin);
      if (target.empty() || target[0] == '#') continue;
      ++refs;
      EXPECT_TRUE(fs::exists(dir / target)) << target;
    }
  EXPECT_GT(refs, 100);
}

TEST(Report, WithoutGnuplotItStillWritesTheDataAndScriptsAndSaysSo) {
  const fs::path d = fs::path(::testing::TempDir()) / ("isu-report-nognuplot-" + std::to_string(::getpid()));
  fs::remove_all(d);
  const auto r = run("report --no-simulation --gnuplot none --orientation case1 --method level --dir " + d.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("gnuplot not found"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(d / "charts/fig2-1.gp"));
  EXPECT_TRUE(fs::exists(d / "data/fig2-1.dat"));
  EXPECT_FALSE(fs::exists(d / "charts/fig2-1.svg"));
  const std::string page = read((d / "index.html").string());
  EXPECT_EQ(page.find("<img"), std::string::npos);
  EXPECT_NE(page.find("not rendered"), std::string::npos);
}

TEST(Report, AWhatIfSpecGivesAWhatIfReport) {
  const fs::path d = fs::path(::testing::TempDir()) / ("isu-report-whatif-" + std::to_string(::getpid()));
  fs::remove_all(d);
  const auto r = run("report --no-simulation --gnuplot none --set gyro.bias=0.001deg/h --dir " + d.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const auto what_if = nlohmann::json::parse(read((d / "budget.json").string()));
  const auto base = nlohmann::json::parse(read((default_report() / "budget.json").string()));
  // The gyrocompass total falls with a ten times better gyro bias.
  EXPECT_LT(what_if["results"][1]["one_sigma"]["total_rotation_arcsec"].get<double>(), base["results"][1]["one_sigma"]["total_rotation_arcsec"].get<double>());
  EXPECT_EQ(run("report --dir " + d.string() + " --trials 0").status, 2);
}

#ifdef ISU_BROWSER_TESTS
TEST(Report, ThePageRendersInHeadlessChromium) {
  const fs::path& dir = default_report();
  const fs::path shot = fs::path(::testing::TempDir()) / ("isu-report-screenshot-" + std::to_string(::getpid()) + ".png");
  const fs::path profile = fs::path(::testing::TempDir()) / ("isu-chromium-profile-" + std::to_string(::getpid()));
  fs::remove(shot);
  fs::remove_all(profile);
  const std::string cmd = std::string(ISU_CHROMIUM) +
                          " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking"
                          " --disable-component-update --disable-sync --user-data-dir=" + profile.string() +
                          " --window-size=1200,2400 --screenshot=" + shot.string() + " file://" + fs::absolute(dir / "index.html").string() +
                          " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const auto png = isu_test::read_png(shot.string());
  ASSERT_TRUE(png.valid) << png.error;
  EXPECT_EQ(png.width, 1200u);
  // Text, tables and the first charts: many colours. A blank page has one.
  EXPECT_GT(png.distinct_colours(), 50u);
}
#endif

}  // namespace
