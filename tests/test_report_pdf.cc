// The report's PDF as a lab engineer sends it (issue 35, ISU_BROWSER_TESTS: headless Chromium and
// poppler-utils): A4 by default or US Letter, a title page with the instrument, the date, isu's
// version and the command, page numbers, no text beyond the page's edge, the answers on the page
// after the title, and no Chromium process left once isu has exited.
#include <cerrno>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "models/units.h"

#include "tests/cli_run.h"

namespace {

namespace fs = std::filesystem;
using isu_test::read;
using isu_test::run;
using isu_test::today_utc;
using isu_test::run_shell;

fs::path folder(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("isu-pdf-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

std::string page_text(const fs::path& pdf, int page) {
  const auto r = run_shell(std::string(ISU_PDFTOTEXT) + " -layout -f " + std::to_string(page) + " -l " + std::to_string(page) + " " + pdf.string() + " -");
  EXPECT_EQ(r.status, 0) << r.out;
  return r.out;
}

struct PageSize {
  double width = 0, height = 0;
};

// Every page's size (pdfinfo -f 1 -l N), in points.
std::vector<PageSize> page_sizes(const fs::path& pdf) {
  const auto r = run_shell(std::string(ISU_PDFINFO) + " -f 1 -l 100000 " + pdf.string());
  EXPECT_EQ(r.status, 0) << r.out;
  std::vector<PageSize> sizes;
  const std::regex size(R"(Page\s+\d+ size:\s+([0-9.]+) x ([0-9.]+) pts)");
  for (std::sregex_iterator it(r.out.begin(), r.out.end(), size), end; it != end; ++it)
    sizes.push_back({std::stod((*it)[1]), std::stod((*it)[2])});
  return sizes;
}

// Whether any process's command line names `path` (Chromium's profile lives inside the report's
// staging folder, beside `path`).
std::vector<std::string> processes_naming(const std::string& path) {
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string pid = e.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos || pid == std::to_string(::getpid())) continue;
    std::string cmd = read((e.path() / "cmdline").string());
    for (char& c : cmd)
      if (c == '\0') c = ' ';
    if (cmd.find(path) != std::string::npos && cmd.find("pdftotext") == std::string::npos) found.push_back(pid + ": " + cmd.substr(0, 200));
  }
  return found;
}

TEST(ReportPdf, AWhatIfPrintsOnA4WithATitlePagePageNumbersAndNothingCut) {
  const fs::path d = folder("a4");
  const auto r = run("report --quiet --set gyro.bias=0.01deg/h --dt 10 --target azimuth=1mrad --pdf --dir " + d.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const fs::path pdf = d / "report.pdf";
  const auto sizes = page_sizes(pdf);
  ASSERT_GE(sizes.size(), 3u);
  EXPECT_LE(sizes.size(), 20u) << "a what-if without the appendix";
  for (const auto& s : sizes) {
    EXPECT_NEAR(s.width, 595.3, 1.5);  // A4: 210 mm x 297 mm
    EXPECT_NEAR(s.height, 841.9, 1.5);
  }
  const int n = int(sizes.size());
  // The title page: the instrument, the date, isu's version, the command; no page number.
  const std::string title = page_text(pdf, 1);
  for (const std::string& part : {std::string("isu what-if report"), std::string("Chart 6-10"), today_utc(), std::string("isu version"),
                                  std::string("isu report --quiet --set gyro.bias=0.01deg/h")})
    EXPECT_NE(title.find(part), std::string::npos) << part << "\n" << title;
  EXPECT_EQ(title.find("page 1 of"), std::string::npos);
  // The answers next, every column of the parts table on the page, and the page numbers.
  const std::string answers = page_text(pdf, 2);
  for (const char* part : {"Answers", "calibration", "quantization", "noise", "combined", "page 2 of " })
    EXPECT_NE(answers.find(part), std::string::npos) << part << "\n" << answers;
  EXPECT_NE(answers.find("page 2 of " + std::to_string(n)), std::string::npos);
  EXPECT_NE(page_text(pdf, n).find("page " + std::to_string(n) + " of " + std::to_string(n)), std::string::npos);
  // No word beyond the page's edges (pdftotext -bbox: every word's box).
  const auto boxes = run_shell(std::string(ISU_PDFTOTEXT) + " -bbox " + pdf.string() + " -");
  ASSERT_EQ(boxes.status, 0);
  const std::regex word(R"re(<word xMin="([0-9.-]+)" yMin="([0-9.-]+)" xMax="([0-9.-]+)" yMax="([0-9.-]+)">)re");
  int words = 0;
  for (std::sregex_iterator it(boxes.out.begin(), boxes.out.end(), word), end; it != end; ++it, ++words) {
    EXPECT_GE(std::stod((*it)[1]), 0.0);
    EXPECT_LE(std::stod((*it)[3]), sizes[0].width) << it->str();
    EXPECT_LE(std::stod((*it)[4]), sizes[0].height) << it->str();
  }
  EXPECT_GT(words, 500);
  // Chromium drops what overflows the page (no box beyond the edge would show it), so the test
  // is that the tables' last columns are in the text: every case's combined total rotation and
  // combined north cone angle, as budget.json has them.
  std::string all;
  for (int p = 2; p <= std::min(n, 4); ++p) all += page_text(pdf, p);
  const auto budget = nlohmann::json::parse(read((d / "budget.json").string()));
  for (const auto& res : budget["results"])
    for (const double v : {res["combined"]["total_rotation_arcsec"].get<double>(), res["combined"]["cone_angles_arcsec"]["north"].get<double>()})
      EXPECT_NE(all.find(isu::format_number(v, 4)), std::string::npos) << v << " is not in the PDF's text";
  EXPECT_FALSE(fs::exists(d / ".chromium-profile"));
  EXPECT_FALSE(fs::exists(d / "chromium.log"));
  // Nothing of Chromium's is left once isu has exited.
  const auto left = processes_naming(d.parent_path().string() + "/" + d.filename().string());
  EXPECT_TRUE(left.empty()) << left.front();
}

// Letter when asked, in a folder whose name has a space and a '#' (the page's file: URL is encoded).
TEST(ReportPdf, LetterWhenAsked) {
  const fs::path d = folder("letter with space#and hash");
  const auto r = run("report --quiet --set gyro.bias=0.01deg/h --orientation case1 --method level --pdf --paper letter --dir '" + d.string() + "'");
  ASSERT_EQ(r.status, 0) << r.out;
  // Quoted for the shell pdfinfo runs in (appended: GCC 12 warns falsely on "'" + string, -Wrestrict).
  const auto sizes = page_sizes(fs::path(std::string(1, '\'').append((d / "report.pdf").string()).append(1, '\'')));
  ASSERT_FALSE(sizes.empty());
  for (const auto& s : sizes) {
    EXPECT_NEAR(s.width, 612.0, 1.5);  // 8.5 in x 11 in
    EXPECT_NEAR(s.height, 792.0, 1.5);
  }
}

// A Chromium that starts a daemon in a session of its own before it prints: the daemon is gone
// when isu has exited.
TEST(ReportPdf, WhatChromiumStartsEndsWithIt) {
  const fs::path base = folder("wrapped");
  fs::create_directories(base);
  const std::string pidfile = (base / "daemon.pid").string(), wrapper = (base / "chromium-wrapper").string();
  isu_test::write(wrapper, "#!/bin/sh\nsetsid sh -c 'echo $$ > " + pidfile + "; exec sleep 300' &\nexec " + std::string(ISU_CHROMIUM) + " \"$@\"\n");
  fs::permissions(wrapper, fs::perms::owner_all);
  const auto r = run("report --quiet --set gyro.bias=0.01deg/h --orientation case1 --method level --pdf --chromium " + wrapper + " --dir " +
                     (base / "r").string());
  ASSERT_EQ(r.status, 0) << r.out;
  ASSERT_TRUE(fs::exists(pidfile));
  const pid_t daemon = pid_t(std::stol(read(pidfile)));
  EXPECT_FALSE(::kill(daemon, 0) == 0 || errno != ESRCH) << "pid " << daemon << " outlived isu";
}

}  // namespace
