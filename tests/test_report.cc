// isu report end to end: every chart is a valid SVG and PNG of sensible size, the page
// references only files that exist (and nothing on the network), the report without gnuplot
// still writes the data and scripts and says so, and (ISU_BROWSER_TESTS) the page renders in
// headless Chromium to a screenshot that is not blank.
#include <sys/stat.h>
#include <sys/wait.h>
#include <chrono>
#include <thread>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <unistd.h>

#include <filesystem>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "reports/chart.h"
#include "reports/report_page.h"
#include "tests/cli_run.h"
#include "tests/png_image.h"
#include "tests/bad_input_cases.h"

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
  // Figures 2-1..2-6, 8 alignment-time charts, 8 breakdowns, the navigation's two, the plan design,
  // Figures 5-3 (2), 5-4, 5-5..5-12, 5-13, Table 5.
  EXPECT_EQ(names.size(), 6u + 8u + 8u + 2u + 1u + 2u + 1u + 8u + 1u + 1u);
  EXPECT_TRUE(std::binary_search(names.begin(), names.end(), "navigation-horizontal-case1"));
  EXPECT_TRUE(std::binary_search(names.begin(), names.end(), "navigation-contributors-case1"));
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
  for (const char* n : {"alignment-time-case1-gyrocompass", "alignment-time-case1-level", "fig5-3-case1", "fig5-4", "fig5-13",
                        "plan-design-gyro-bias"})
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
      if (target.rfind("data:image/svg+xml;base64,", 0) == 0) continue;  // an embedded chart
      ++refs;
      EXPECT_TRUE(fs::exists(dir / target)) << target;
    }
  EXPECT_GT(refs, 100);
}

TEST(Report, EveryChartIsEmbeddedInThePageAsItsOwnSvg) {
  const fs::path& dir = default_report();
  const std::string page = read((dir / "index.html").string());
  const auto names = chart_names(dir);
  std::size_t embedded = 0;
  for (std::size_t at = page.find("<img src=\"data:image/svg+xml;base64,"); at != std::string::npos;
       at = page.find("<img src=\"data:image/svg+xml;base64,", at + 1))
    ++embedded;
  EXPECT_EQ(embedded, names.size());
  // The first chart's data URI is its SVG file, byte for byte.
  const std::string svg = read((dir / "charts" / (names.front() + ".svg")).string());
  const std::string uri = "data:image/svg+xml;base64," + isu::base64(svg);
  EXPECT_NE(page.find(uri), std::string::npos) << names.front();
  EXPECT_EQ(page.find("<img src=\"charts/"), std::string::npos);
}

TEST(Report, Base64MatchesTheStandardAlphabetAndPadding) {
  EXPECT_EQ(isu::base64(""), "");
  EXPECT_EQ(isu::base64("f"), "Zg==");
  EXPECT_EQ(isu::base64("fo"), "Zm8=");
  EXPECT_EQ(isu::base64("foo"), "Zm9v");
  EXPECT_EQ(isu::base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(isu::base64(std::string("\xff\xfe\x00", 3)), "//4A");
}

TEST(Report, FiguresWhoseCurvesSpanDecadesUseALogAxisAndSayWhatIsBelowIt) {
  const fs::path& dir = default_report();
  for (const char* n : {"fig2-3", "fig2-4", "fig2-5", "fig2-6"}) {
    const std::string gp = read((dir / "charts" / (std::string(n) + ".gp")).string());
    EXPECT_NE(gp.find("set logscale x"), std::string::npos) << n;
    EXPECT_EQ(gp.find("set xrange [0:*]"), std::string::npos) << n;
  }
  // The rule itself: within two decades the axis stays linear; beyond, a zero series and one
  // wholly below the range are named in the caption.
  isu::Chart near;
  near.series = {{"a", {1.0, 2.0}, {1.0, 2.0}}, {"b", {50.0, 90.0}, {1.0, 2.0}}};
  isu::use_log_x_where_it_spans_decades(near, 3.0);
  EXPECT_FALSE(near.logx);
  EXPECT_EQ(near.caption, "");
  isu::Chart far;
  far.x_from_zero = true;
  far.series = {{"big", {1.0, 0.5}, {1.0, 2.0}}, {"small", {1e-6, 2e-6}, {1.0, 2.0}}, {"tiny", {1e-9, 1e-9}, {1.0, 2.0}},
                {"none", {0.0, 0.0}, {1.0, 2.0}}};
  isu::use_log_x_where_it_spans_decades(far, 6.0);
  EXPECT_TRUE(far.logx);
  EXPECT_FALSE(far.x_from_zero);
  EXPECT_DOUBLE_EQ(far.x_min, 1e-6);
  EXPECT_EQ(far.caption.find("small"), std::string::npos) << far.caption;  // at the range's bottom: drawn
  EXPECT_NE(far.caption.find("tiny (at most 1e-09)"), std::string::npos) << far.caption;
  EXPECT_NE(far.caption.find("none (zero)"), std::string::npos) << far.caption;
  EXPECT_NE(isu::gnuplot_script(far).find("set xrange [9.99e-07:1.6]"), std::string::npos) << isu::gnuplot_script(far);
}

TEST(Report, AWhatIfReportNamesEveryInputAndClaimsNoneOfTheSources) {
  const fs::path d = fs::path(::testing::TempDir()) / ("isu-report-named-" + std::to_string(::getpid()));
  fs::remove_all(d);
  const std::string spec = std::string(ISU_SOURCE_DIR) + "/cases/instruments/modern-navigation-grade.json";
  const std::string spectra = std::string(ISU_SOURCE_DIR) + "/cases/spectra/modern-mems-and-quiet-lab.json";
  const auto r = run("report --no-simulation --spec " + spec + " --spectra " + spectra +
                     " --set gyro.bias=0.5deg/h --set 'accelerometer.bias=200 ug' --latitude 52 --dt 2 --dir " + d.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string page = read((d / "index.html").string());
  for (const std::string& part : std::vector<std::string>{"isu what-if report", spec, spectra, std::string("gyro.bias=0.5deg/h"), std::string("accelerometer.bias=200 ug"),
                                 std::string("52 deg"), std::string("2 min"), std::string("the spectra of ") + spectra,
                                 std::string("5 to 60 min, 56 points"), std::string("1 to 120 min, 36 points")})
    EXPECT_NE(page.find(isu::html_escape(part)), std::string::npos) << part;
  EXPECT_NE(page.find("isu version"), std::string::npos);
  EXPECT_NE(page.find("<code>isu report --no-simulation --spec"), std::string::npos);
  // Its captions never claim the source's spectra, and it draws none of the source's points.
  EXPECT_EQ(page.find("of the source's Appendix A spectra"), std::string::npos);
  for (const auto& n : chart_names(d)) {
    const std::string gp = read((d / "charts" / (n + ".gp")).string());
    EXPECT_EQ(gp.find("Section 3.3 printed"), std::string::npos) << n;
  }
  EXPECT_NE(page.find("Section 3.3 points are not drawn"), std::string::npos);
  // The report of the source's own inputs says so, and draws them.
  const std::string base = read((default_report() / "index.html").string());
  EXPECT_EQ(base.find("what-if"), std::string::npos);
  EXPECT_NE(base.find("of the source's Appendix A spectra"), std::string::npos);
  EXPECT_NE(read((default_report() / "charts/alignment-time-case1-level.gp").string()).find("Section 3.3 printed"), std::string::npos);
}

TEST(Report, APdfWithoutChromiumIsRefusedBeforeAnythingIsWritten) {
  const fs::path d = fs::path(::testing::TempDir()) / ("isu-report-nopdf-" + std::to_string(::getpid()));
  fs::remove_all(d);
  const auto r = run("report --no-simulation --pdf --chromium isu-no-such-chromium --dir " + d.string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--pdf"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("isu-no-such-chromium"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("allowed:"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d));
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

// Runs headless Chromium on a page; "" when it failed.
std::string chromium_dom(const fs::path& page, const std::string& tag) {
  const fs::path profile = fs::path(::testing::TempDir()) / ("isu-chromium-" + tag + "-" + std::to_string(::getpid()));
  const fs::path out = fs::path(::testing::TempDir()) / ("isu-chromium-" + tag + "-" + std::to_string(::getpid()) + ".html");
  fs::remove_all(profile);
  const std::string cmd = std::string(ISU_CHROMIUM) +
                          " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking"
                          " --disable-component-update --disable-sync --user-data-dir=" + profile.string() +
                          " --virtual-time-budget=20000 --dump-dom file://" + fs::absolute(page).string() + " > " + out.string() + " 2>/dev/null";
  if (std::system(cmd.c_str()) != 0) return "";
  return read(out.string());
}

TEST(Report, ThePageCopiedAloneToAnotherFolderRendersEveryChart) {
  const fs::path& dir = default_report();
  const fs::path alone = fs::path(::testing::TempDir()) / ("isu-report-alone-" + std::to_string(::getpid()));
  fs::remove_all(alone);
  fs::create_directories(alone);
  // The page alone, with a probe (for this test only) that counts the images the browser decoded.
  std::string page = read((dir / "index.html").string());
  const std::string probe =
      "<script>window.addEventListener('load', function () { var n = 0, ok = 0; for (const i of document.images) { ++n;"
      " if (i.complete && i.naturalWidth > 0) ++ok; } document.body.setAttribute('data-images', ok + '/' + n); });</script></body>";
  page.replace(page.rfind("</body>"), 7, probe);
  isu_test::write((alone / "index.html").string(), page);
  const std::string dom = chromium_dom(alone / "index.html", "alone");
  const std::string n = std::to_string(chart_names(dir).size());
  EXPECT_NE(dom.find("data-images=\"" + n + "/" + n + "\""), std::string::npos) << dom.substr(0, 300);
  // The probe can fail: the same page with its charts linked rather than embedded decodes none.
  std::string linked = page;
  for (std::size_t at = linked.find("data:image/svg+xml;base64,"); at != std::string::npos; at = linked.find("data:image/svg+xml;base64,", at)) {
    const std::size_t end = linked.find('"', at);
    linked.replace(at, end - at, "charts/missing.svg");
  }
  isu_test::write((alone / "linked.html").string(), linked);
  EXPECT_NE(chromium_dom(alone / "linked.html", "linked").find("data-images=\"0/" + n + "\""), std::string::npos);
}

TEST(Report, ThePdfsFirstPageIsNotBlank) {
  const fs::path d = fs::path(::testing::TempDir()) / ("isu-report-pdf-" + std::to_string(::getpid()));
  fs::remove_all(d);
  const auto r = run("report --no-simulation --pdf --dir " + d.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("the PDF: " + (d / "report.pdf").string()), std::string::npos) << r.out;
  const std::string pdf = read((d / "report.pdf").string());
  ASSERT_EQ(pdf.rfind("%PDF-", 0), 0u);
  EXPECT_FALSE(fs::exists(d / ".chromium-profile"));
  // The first page as an image (poppler's pdftoppm): text and tables, not one colour.
  const fs::path stem = fs::path(::testing::TempDir()) / ("isu-report-pdf-page-" + std::to_string(::getpid()));
  const std::string cmd = std::string(ISU_PDFTOPPM) + " -png -r 60 -f 1 -l 1 -singlefile " + (d / "report.pdf").string() + " " + stem.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const auto png = isu_test::read_png(stem.string() + ".png");
  ASSERT_TRUE(png.valid) << png.error;
  EXPECT_GT(png.width, 400u);
  EXPECT_GT(png.distinct_colours(), 20u);
  // A chart page too: the PDF carries the embedded charts (Figure 2-1 is on a later page).
  const std::string cmd4 = std::string(ISU_PDFTOPPM) + " -png -r 60 -f 4 -l 4 -singlefile " + (d / "report.pdf").string() + " " + stem.string() + "-4";
  ASSERT_EQ(std::system(cmd4.c_str()), 0) << cmd4;
  EXPECT_GT(isu_test::read_png(stem.string() + "-4.png").distinct_colours(), 20u);
}
#endif

}  // namespace

namespace {

TEST(ReportInputs, NameWhatDiffersFromTheSourcesInputsAndWhereTheNoiseComesFrom) {
  isu::BudgetRequest request;
  isu::ReportInputs in;
  EXPECT_TRUE(in.source_inputs(request));
  EXPECT_EQ(in.noise_label(request), "the source's Appendix A spectra");
  in.sets = {"gyro.bias=0.001deg/h"};
  request.earth.latitude_rad *= 0.5;
  EXPECT_FALSE(in.source_inputs(request));
  EXPECT_EQ(in.differences(request), "1 --set and the latitude");
  in.spectra_file = "lab.json";
  EXPECT_EQ(in.differences(request), "1 --set, the spectra lab.json and the latitude");
  EXPECT_EQ(in.noise_label(request), "the spectra of lab.json");
  request.spec = isu::load_instrument_spec(std::string(ISU_SOURCE_DIR) + "/cases/instruments/tactical-mems.json");
  EXPECT_EQ(in.noise_label(request), "the spec's datasheet noise with the laboratory terms of the spectra of lab.json");
  // Another laboratory (--laboratory none: a still pier) is a what-if too; --laboratory source is not.
  isu::ReportInputs lab;
  lab.laboratory = "source";
  EXPECT_TRUE(lab.source_inputs(isu::BudgetRequest{}));
  lab.laboratory = "none";
  EXPECT_EQ(lab.differences(isu::BudgetRequest{}), "the laboratory none");
}

}  // namespace

// The report's folder as bad input: built beside its target and never replacing other files;
// missing parents, trailing slashes, long names and link loops; a failing or relative gnuplot. (The
// folder's handling is the same for every report: these build ones without the appendix, the
// quickest.)
namespace {
using namespace isu_test;  // run, file, temp, expect_one_clear_message, ... (tests/cli_run.h, bad_input_cases.h)

TEST(Report, AReportIsBuiltBesideItsFolderAndNeverReplacesOtherFiles) {
  const fs::path mine = temp("not_a_report");
  fs::remove_all(mine);
  fs::create_directories(mine);
  write((mine / "thesis.tex").string(), "precious");
  expect_one_clear_message({{"report --no-simulation --appendix none --gnuplot none --dir " + mine.string(), {"--dir", "not_a_report", "not an earlier isu report"}}});
  EXPECT_EQ(read((mine / "thesis.tex").string()), "precious");

  const fs::path dir = temp("report_staged");
  fs::remove_all(dir);
  ASSERT_EQ(run("report --quiet --no-simulation --appendix none --gnuplot none --dir " + dir.string()).status, 0);
  const std::string page = read((dir / "index.html").string());
  ASSERT_FALSE(page.empty());
  EXPECT_TRUE(fs::exists(dir / ".isu-report"));
  // A rerun that fails midway (gnuplot fails) leaves the earlier report whole and no temporary folder.
  const auto failed = run("report --quiet --no-simulation --appendix none --gnuplot false --dir " + dir.string());
  EXPECT_NE(failed.status, 0) << failed.out;
  EXPECT_EQ(read((dir / "index.html").string()), page);
  for (const auto& e : fs::directory_iterator(dir.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".report_staged.isu-"), std::string::npos) << e.path();
  // A rerun that succeeds replaces it.
  EXPECT_EQ(run("report --quiet --no-simulation --appendix none --gnuplot none --dir " + dir.string()).status, 0);
  EXPECT_TRUE(fs::exists(dir / "index.html"));
}

}  // namespace

namespace isu {
namespace {
using namespace isu_test;  // run, run_shell, temp, read, write, ... (tests/cli_run.h)

// report --dir: missing parents are made (the docs promise it), "rep/" is "rep", a name of 255 bytes
// is staged under a short name; a name of 256 bytes and a loop of links are bad input (exit 2), not
// an output error found after the work.
TEST(Report, ParentsTrailingSlashesLongNamesAndLinkLoops) {
  const std::string base = temp(std::string("report-dirs") + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(base);
  std::filesystem::create_directories(base);
  const std::string report = "report --quiet --no-simulation --appendix none --gnuplot none --dir ";
  auto r = isu_test::run(report + base + "/a/b/c/rep");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(std::filesystem::exists(base + "/a/b/c/rep/index.html"));
  r = isu_test::run(report + base + "/slash/");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(std::filesystem::exists(base + "/slash/index.html"));
  r = isu_test::run(report + base + "/" + std::string(255, 'r'));
  EXPECT_EQ(r.status, 0) << r.out;
  r = isu_test::run(report + base + "/" + std::string(256, 'r'));
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("has a name of 256 bytes"), std::string::npos) << r.out;
  ::unlink((base + "/loop1").c_str());
  ::unlink((base + "/loop2").c_str());
  ASSERT_EQ(::symlink((base + "/loop1").c_str(), (base + "/loop2").c_str()), 0);
  ASSERT_EQ(::symlink((base + "/loop2").c_str(), (base + "/loop1").c_str()), 0);
  r = isu_test::run(report + base + "/loop1/rep");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("Too many levels of symbolic links"), std::string::npos) << r.out;
  for (const auto& e : std::filesystem::directory_iterator(base))
    EXPECT_EQ(e.path().filename().string().find(".isu-"), std::string::npos) << e.path();  // no staging left behind
}

// A --gnuplot that fails is bad input named as such (exit 2), not an internal error (exit 4); a
// relative --gnuplot ./script is found from where isu was started, not from the staging folder.
TEST(Report, AFailingOrRelativeGnuplot) {
  const std::string base = temp(std::string("report-gnuplot") + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(base);
  std::filesystem::create_directories(base);
  isu_test::write(base + "/fail.sh", "#!/bin/sh\nexit 1\n");
  isu_test::write(base + "/wrap.sh", "#!/bin/sh\nexec gnuplot \"$@\"\n");
  ::chmod((base + "/fail.sh").c_str(), 0755);
  ::chmod((base + "/wrap.sh").c_str(), 0755);
  const std::string report = "report --quiet --no-simulation --appendix none --dir ";
  auto r = run_shell("cd " + base + " && " + ISU_BINARY + " " + report + "r1 --gnuplot ./fail.sh");
  EXPECT_EQ(r.status, 2) << r.out;
  const std::string script = std::filesystem::path(base + "/fail.sh").lexically_normal().string();
  EXPECT_NE(r.out.find("--gnuplot: \"" + script + "\" failed on the report's scripts"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(base + "/r1"));
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) {
    r = run_shell("cd " + base + " && " + ISU_BINARY + " " + report + "r2 --gnuplot ./wrap.sh");
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_TRUE(std::filesystem::exists(base + "/r2/index.html"));
  }
}

}  // namespace
}  // namespace isu
