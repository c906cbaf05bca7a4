// --format json|csv (issue 35): budget, caltime, allan, calibrate and navigate write a CSV table with
// a header row and units in the column names, row for row and number for number the JSON
// document's; an --out extension that contradicts --format is refused naming both.
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "models/document_csv.h"
#include "tests/bad_input_cases.h"
#include "tests/cli_run.h"

namespace {

namespace fs = std::filesystem;
using isu_test::read;
using isu_test::run;

// A small RFC 4180 reader for the test: quoted fields, doubled quotes, line breaks inside quotes.
std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1);
  std::string f;
  bool quoted = false, was_quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') f += '"', ++i;
      else if (c == '"') quoted = false;
      else f += c;
    } else if (c == '"') {
      quoted = was_quoted = true;
    } else if (c == ',') {
      rows.back().push_back(f), f.clear();
    } else if (c == '\n') {
      rows.back().push_back(f), f.clear();
      rows.emplace_back();
    } else {
      f += c;
    }
  }
  if (rows.back().empty()) rows.pop_back();
  (void)was_quoted;
  return rows;
}

std::size_t index_of(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

std::string scratch(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("isu-csv-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return (d / name).string();
}

TEST(CsvText, QuotesWhatNeedsItAndReadsBack) {
  isu::CsvTable t;
  t.header = {"plain", "comma", "quote", "newline"};
  t.rows = {{"a", "b,c", "say \"hi\"", "one\ntwo"}};
  const std::string text = isu::csv_text(t);
  EXPECT_EQ(text, "plain,comma,quote,newline\na,\"b,c\",\"say \"\"hi\"\"\",\"one\ntwo\"\n");
  const auto back = parse_csv(text);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1], t.rows[0]);
  EXPECT_EQ(isu::unit_suffix("deg/h"), "deg_per_h");
  EXPECT_EQ(isu::unit_suffix("m/s^2"), "m_per_s2");
  EXPECT_EQ(isu::unit_suffix("(deg/h)^2"), "deg_per_h2");
  EXPECT_EQ(isu::unit_suffix("1"), "");
}

// The same command written as JSON and as CSV: one row per result, and the CSV's numbers are the
// JSON's, exactly.
TEST(CsvOutput, TheBudgetsTableIsItsJsonRowForRow) {
  const std::string json = scratch("b.json"), csv = scratch("b.csv");
  ASSERT_EQ(run("budget --quiet --dt 10 --out " + json).status, 0);
  ASSERT_EQ(run("budget --quiet --dt 10 --out " + csv).status, 0);  // .csv: CSV without --format
  const auto doc = nlohmann::json::parse(read(json));
  const auto rows = parse_csv(read(csv));
  ASSERT_EQ(rows.size(), doc["results"].size() + 1);
  const auto& h = rows[0];
  for (std::size_t i = 0; i < doc["results"].size(); ++i) {
    const auto& r = doc["results"][i];
    const auto& row = rows[i + 1];
    ASSERT_EQ(row.size(), h.size());
    EXPECT_EQ(row[index_of(h, "orientation")], r["orientation"].get<std::string>());
    EXPECT_EQ(row[index_of(h, "method")], r["method"].get<std::string>());
    EXPECT_EQ(std::stod(row[index_of(h, "combined_total_arcsec")]), r["combined"]["total_rotation_arcsec"].get<double>());
    EXPECT_EQ(std::stod(row[index_of(h, "one_sigma_north_arcsec")]), r["one_sigma"]["cone_angles_arcsec"]["north"].get<double>());
    EXPECT_EQ(std::stod(row[index_of(h, "noise_azimuth_arcsec")]), r["noise"]["azimuth_arcsec"].get<double>());
  }
}

TEST(CsvOutput, NavigateCaltimeAndCalibrateWriteTablesWithUnitsInTheirNames) {
  const std::string nav = scratch("n.json");
  ASSERT_EQ(run("navigate --quiet --out " + nav).status, 0);
  const auto n = nlohmann::json::parse(read(nav));
  const auto rows = parse_csv(run("navigate --quiet --format csv --out -").out);
  ASSERT_EQ(rows.size(), n["times_s"].size() + 1);
  const auto& h = rows[0];
  EXPECT_EQ(h[0], "time_s");
  const std::size_t k = rows.size() / 2;
  EXPECT_EQ(std::stod(rows[k][index_of(h, "position_horizontal_one_sigma_m")]), n["position_one_sigma_m"]["horizontal"][k - 1].get<double>());
  EXPECT_EQ(std::stod(rows[k][index_of(h, "velocity_north_one_sigma_m_per_s")]), n["velocity_one_sigma_m_s"]["north"][k - 1].get<double>());
  EXPECT_EQ(std::stod(rows[k][index_of(h, "cep50_m")]), n["cep50_m"][k - 1].get<double>());

  const std::string ct = scratch("c.json");
  ASSERT_EQ(run("caltime --quiet --out " + ct).status, 0);
  const auto c = nlohmann::json::parse(read(ct));
  const auto crow = parse_csv(run("caltime --quiet --format csv --out -").out);
  std::size_t expected = 1;
  for (const auto& curve : c["curves"]) expected += curve["dt_s"].size();
  ASSERT_EQ(crow.size(), expected);
  EXPECT_EQ(std::stod(crow[1][index_of(crow[0], "noise_beta1_deg_per_h")]), c["curves"][0]["noise"]["beta1"][0].get<double>());
  EXPECT_EQ(std::stod(crow[1][index_of(crow[0], "dt_s")]), c["curves"][0]["dt_s"][0].get<double>());

  const std::string readings = scratch("readings.json"), cal = scratch("cal.json"), calcsv = scratch("cal.csv");
  ASSERT_EQ(run("simulate-calibration --quiet --plan " + std::string(ISU_SOURCE_DIR) + "/cases/plans/standard-24-with-rotations.json --noise source --out " +
                readings).status, 0);
  ASSERT_EQ(run("calibrate --quiet --readings " + readings + " --out " + cal).status, 0);
  ASSERT_EQ(run("calibrate --quiet --readings " + readings + " --format csv --out " + calcsv).status, 0);
  const auto j = nlohmann::json::parse(read(cal));
  const auto prow = parse_csv(read(calcsv));
  ASSERT_EQ(prow.size(), j["parameters"].size() + 1);
  for (std::size_t i = 0; i < j["parameters"].size(); ++i) {
    EXPECT_EQ(prow[i + 1][index_of(prow[0], "name")], j["parameters"][i]["name"].get<std::string>());
    EXPECT_EQ(prow[i + 1][index_of(prow[0], "unit")], j["parameters"][i]["unit"].get<std::string>());
    EXPECT_EQ(std::stod(prow[i + 1][index_of(prow[0], "one_sigma")]), j["parameters"][i]["one_sigma"].get<double>());
  }
}

TEST(CsvOutput, AllanWritesEveryChannelDeviationAndTau) {
  const std::string dir = ISU_XSENS_DIR;
  const std::string logs = "--log-gyro " + dir + "/xsens_gyro.txt --log-accel " + dir + "/xsens_acc.txt --end 40 --allow-motion";
  const std::string json = scratch("a.json"), csv = scratch("a.csv");
  ASSERT_EQ(run("allan --quiet " + logs + " --out " + json).status, 0);
  ASSERT_EQ(run("allan --quiet " + logs + " --out " + csv).status, 0);
  const auto a = nlohmann::json::parse(read(json));
  const auto rows = parse_csv(read(csv));
  std::size_t expected = 1;
  for (const auto& ch : a["channels"])
    for (const auto& [name, pts] : ch["deviations"].items()) expected += pts.size();
  ASSERT_EQ(rows.size(), expected);
  const auto& h = rows[0];
  const auto& first = a["channels"][0]["deviations"]["oadev"][0];
  EXPECT_EQ(rows[1][index_of(h, "channel")], a["channels"][0]["channel"].get<std::string>());
  EXPECT_EQ(std::stod(rows[1][index_of(h, "tau_s")]), first["tau_s"].get<double>());
  EXPECT_EQ(std::stod(rows[1][index_of(h, "value_rad_per_s")]), first["deviation"].get<double>());
}

TEST(CsvOutput, AnExtensionThatContradictsTheFormatIsRefused) {
  const std::string j = scratch("x.json"), c = scratch("x.csv");
  isu_test::expect_one_clear_message({
      {"budget --format csv --out " + j, {"--out", "x.json", "--format is csv", ".csv"}},
      {"navigate --format json --out " + c, {"--out", "x.csv", "--format is json", ".json"}},
      {"caltime --format xml --out " + j, {"--format", "\"xml\"", "json, csv"}},
  });
  EXPECT_FALSE(fs::exists(j));
  EXPECT_FALSE(fs::exists(c));
  // Another extension takes either format.
  const std::string txt = scratch("x.txt");
  ASSERT_EQ(run("budget --quiet --format csv --out " + txt).status, 0);
  EXPECT_EQ(read(txt).rfind("orientation,method,", 0), 0u);
}

}  // namespace
