#include "reports/report_run.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <string>
#include <thread>
#include <vector>
#include <nlohmann/json.hpp>

#include "budget/budget_json.h"
#include "caltime/caltime.h"
#include "models/cases_dir.h"
#include "models/input_error.h"
#include "models/output_file.h"
#include "models/units.h"
#include "models/version.h"
#include "reports/external_programs.h"
#include "reports/report_charts.h"
#include "reports/report_page.h"
#include "verify/published_simulation.h"

namespace isu {
namespace fs = std::filesystem;
namespace {

// The report marks its folder so that a later run knows it may replace it (models/output_file.h).
constexpr const char* kReportMarker = ".isu-report";

// The last lines of gnuplot's log, for the message: the log goes with the unfinished folder.
std::string read_log(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  std::vector<std::string> lines;
  while (std::getline(in, line))
    if (!line.empty()) lines.push_back(line);
  for (std::size_t i = lines.size() > 3 ? lines.size() - 3 : 0; i < lines.size(); ++i) last += (last.empty() ? "" : " | ") + excerpt(lines[i]);
  return last.empty() ? "(gnuplot wrote nothing to its log)" : last;
}

// Renders the scripts with one gnuplot per core, each on every n-th script; their logs are
// joined into gnuplot.log (the warnings go there, not to the terminal).
void run_gnuplot(const std::string& gnuplot, const std::string& option, const fs::path& build, const std::vector<std::string>& scripts) {
  const std::size_t n = std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, std::max<std::size_t>(1, scripts.size()));
  std::vector<std::future<int>> runs;
  for (std::size_t part = 0; part < n; ++part) {
    std::string cmd = "cd " + shell_quoted(build.string()) + " && " + shell_quoted(gnuplot);
    for (std::size_t i = part; i < scripts.size(); i += n) cmd.append(" ").append(shell_quoted(scripts[i]));
    cmd.append(" > gnuplot-").append(std::to_string(part)).append(".log 2>&1");
    runs.push_back(std::async(std::launch::async, [cmd] { return std::system(cmd.c_str()); }));
  }
  bool failed = false;
  for (auto& r : runs) failed |= r.get() != 0;
  std::string log;
  for (std::size_t part = 0; part < n; ++part) {
    const fs::path p = build / ("gnuplot-" + std::to_string(part) + ".log");
    std::ifstream in(p);
    log.append(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    std::error_code ec;
    fs::remove(p, ec);
  }
  write_output((build / "gnuplot.log").string(), log);
  // The program --gnuplot names does not render the scripts: bad input to fix (exit 2), not isu's fault.
  if (failed)
    throw InputError(option, "\"" + excerpt(gnuplot) + "\" failed on the report's scripts: " + read_log(build / "gnuplot.log") +
                                      "; allowed: a working gnuplot (Debian's gnuplot-nox), or --gnuplot none for the data and scripts alone");
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// index.html printed to PDF by headless Chromium: the page as a browser shows it, charts
// included (they are embedded). The profile is a throwaway folder inside the staged report.
void print_pdf(const std::string& chromium, const fs::path& folder) {
  const fs::path profile = folder / ".chromium-profile";
  const std::string cmd = shell_quoted(chromium) +
                          " --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking"
                          " --disable-component-update --disable-sync --user-data-dir=" + shell_quoted(profile.string()) +
                          " --no-pdf-header-footer --print-to-pdf=" + shell_quoted((folder / "report.pdf").string()) + " " +
                          shell_quoted("file://" + fs::absolute(folder / "index.html").string()) + " > " +
                          shell_quoted((folder / "chromium.log").string()) + " 2>&1";
  const int status = std::system(cmd.c_str());
  fs::remove_all(profile);
  if (status != 0 || !fs::exists(folder / "report.pdf") || fs::file_size(folder / "report.pdf") == 0)
    throw std::runtime_error("headless Chromium did not print the page to PDF: " + read_log(folder / "chromium.log"));
  fs::remove(folder / "chromium.log");
}

}  // namespace

bool ReportOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  if (dir.empty()) return fail("ReportOptions.dir: empty; allowed: a folder path");
  if (trials < 0 || trials > 100000)
    return fail("ReportOptions.trials: " + std::to_string(trials) + " is not allowed; allowed: a whole number from 0 (no simulation) to 100000");
  if (gnuplot.empty()) return fail("ReportOptions.gnuplot: empty; allowed: a program name or path, or \"none\"");
  if (pdf && chromium.empty()) return fail("ReportOptions.chromium: empty; allowed: a program name or path");
  return request.IsValid(why);
}

ReportOutcome write_report(const ReportOptions& o) {
  if (std::string why; !o.IsValid(&why)) throw InputError("", why);
  const std::string& prefix = o.option_prefix;
  // Checks the folder (check_output_directory) and refuses one that is not an earlier report,
  // before anything is computed.
  StagedFolder staged(o.dir, prefix + "dir", kReportMarker);
  const fs::path& build = staged.path();
  // A path with a folder in it ("./my-gnuplot") is taken from where isu was started: gnuplot runs in
  // the report's staging folder.
  std::string gnuplot = o.gnuplot;
  if (gnuplot.find('/') != std::string::npos) gnuplot = fs::absolute(gnuplot).lexically_normal().string();
  if (o.pdf && !program_exists(o.chromium))
    throw InputError(prefix + "pdf", "needs headless Chromium to print the page, and \"" + excerpt(o.chromium) +
                                         "\" was not found; allowed: install Debian's chromium, or name the program with " + prefix + "chromium");
  if (o.pdf && !program_exists(gnuplot))
    throw InputError(prefix + "pdf", "a PDF without its charts is not made: gnuplot \"" + excerpt(gnuplot) +
                                         "\" was not found; allowed: install gnuplot-nox, or leave out " + prefix + "pdf");

  const BudgetRequest& request = o.request;
  const CaltimeSpectra& spectra = request.spectra;
  ReportContent content;
  content.request = request;
  content.inputs = o.inputs;
  const std::string noise_label = content.inputs.noise_label(request);
  content.budget = run_budget(request);
  content.simulation_trials = o.trials;
  const std::string published_dir = cases_dir("published"), presets_dir = cases_dir("simulate");
  SimulationVerifier simulation(presets_dir);
  const auto published = load_published(published_dir, prefix + "published");
  // The verification (most of it the Table 5 simulations) runs beside the charts that do not need
  // it; the simulation charts below wait for it.
  std::future<std::vector<VerifyOutcome>> verification =
      std::async(std::launch::async, [&] { return verify_records(published, std::ref(simulation)); });

  CaltimeConditions caltime;
  caltime.spec = request.spec;
  caltime.earth = request.earth;
  content.chart_groups.emplace_back("Calibration-coefficient error against data time (Figures 2-1..2-6)",
                                    calibration_time_charts(caltime, spectra, noise_label));
  content.chart_groups.emplace_back("Alignment error against alignment time",
                                    alignment_time_charts(request, content.budget, spectra,
                                                          content.inputs.source_inputs(request) ? published : std::vector<PublishedRecord>{},
                                                          noise_label));
  content.chart_groups.emplace_back("One-sigma variance by contributing coefficient", contributor_charts(content.budget, 12));
  content.chart_groups.emplace_back("What the calibration costs in navigation (isu navigate)", navigation_charts(request));
  content.chart_groups.emplace_back("Calibration plans: designed against standard (isu design-plan)",
                                    plan_design_charts(request.spec, request.earth, cases_dir("plans")));
  if (o.log)
    content.chart_groups.emplace_back("Allan deviation from the log",
                                      allan_charts(analyse_allan(*o.log, {}, o.calibration, o.log_start_s, o.log_end_s)));
  content.verification = verification.get();
  if (o.trials > 0)
    content.chart_groups.emplace_back("Monte Carlo alignment simulation (Figures 5-3..5-13, Tables 5-1..5-4)",
                                      simulation_charts(o.trials, presets_dir, content.verification));

  ReportFiles files;
  std::vector<std::string> scripts;
  for (const auto& [heading, charts] : content.chart_groups)
    for (const auto& ch : charts) {
      add_chart_files(ch, files);
      scripts.push_back("charts/" + ch.name + ".gp");
    }
  nlohmann::json budget_json = budget_to_json(request, content.budget);
  require_finite(budget_json);
  files.emplace_back("budget.json", budget_json.dump(2) + "\n");

  fs::create_directories(build / "data");
  fs::create_directories(build / "charts");
  files.emplace_back(kReportMarker, std::string("an isu report, written by isu ") + isu_version() + "; isu report --dir replaces this folder whole\n");
  for (const auto& [path, text] : files) write_output((build / path).string(), text);

  content.charts_rendered = program_exists(gnuplot);
  if (content.charts_rendered) {
    run_gnuplot(gnuplot, prefix + "gnuplot", build, scripts);
    for (const auto& s : scripts) {
      const fs::path stem = build / fs::path(s).replace_extension("");
      for (const char* ext : {".svg", ".png"})
        if (!fs::exists(stem.string() + ext)) throw std::runtime_error("gnuplot did not write " + stem.string() + ext);
      content.chart_svgs[stem.filename().string()] = read_text(stem.string() + ".svg");
    }
  } else {
    content.note = "gnuplot (Debian package gnuplot-nox) was not found: the chart data and gnuplot scripts are written, the charts are not.";
  }
  write_output((build / "index.html").string(), report_page(content));
  if (o.pdf) print_pdf(o.chromium, build);
  staged.commit();

  ReportOutcome out;
  out.dir = o.dir;
  out.index_html = (fs::path(o.dir) / "index.html").string();
  if (o.pdf) out.pdf = (fs::path(o.dir) / "report.pdf").string();
  out.charts = int(scripts.size());
  out.verified_records = int(content.verification.size());
  out.charts_rendered = content.charts_rendered;
  return out;
}

}  // namespace isu
