#include "reports/report_run.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <mutex>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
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
#include "reports/child_process.h"
#include "reports/chromium_printer.h"
#include "reports/external_programs.h"
#include "reports/report_charts.h"
#include "budget/target_answer_text.h"
#include "reports/report_page.h"
#include "verify/published_simulation.h"

namespace isu {
namespace fs = std::filesystem;
namespace {

// The report marks its folder so that a later run knows it may replace it (models/output_file.h).
constexpr const char* kReportMarker = ".isu-report";


// Renders the scripts with one gnuplot per core, each on every n-th script; their logs are
// joined into gnuplot.log (the warnings go there, not to the terminal). `done(k)` after each
// gnuplot that ends, with the number of scripts rendered so far.
void run_gnuplot(const std::string& gnuplot, const std::string& option, const fs::path& build, const std::vector<std::string>& scripts,
                 const std::function<void(int)>& done) {
  const std::size_t n = std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, std::max<std::size_t>(1, scripts.size()));
  std::vector<std::future<int>> runs;
  std::mutex mutex;
  int rendered = 0;
  for (std::size_t part = 0; part < n; ++part) {
    ChildRun run;
    run.argv = {gnuplot};
    for (std::size_t i = part; i < scripts.size(); i += n) run.argv.push_back(scripts[i]);
    const int count = int(run.argv.size()) - 1;
    run.cwd = build.string();
    run.stdout_path = run.stderr_path = (build / ("gnuplot-" + std::to_string(part) + ".log")).string();
    runs.push_back(std::async(std::launch::async, [run, count, &mutex, &rendered, &done] {
      const int status = run_child(run);
      std::lock_guard<std::mutex> lock(mutex);
      rendered += count;
      if (done) done(rendered);
      return status;
    }));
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
    throw InputError(option, "\"" + excerpt(gnuplot) + "\" failed on the report's scripts: " + log_tail((build / "gnuplot.log").string(), "gnuplot") +
                                      "; allowed: a working gnuplot (Debian's gnuplot-nox), or --gnuplot none for the data and scripts alone");
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Today's date (UTC), YYYY-MM-DD, for the title page.
std::string today_utc() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[16];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", &tm);
  return buf;
}

}  // namespace

const char* report_appendix_name(ReportAppendix a) { return a == ReportAppendix::kNone ? "none" : "verification"; }
const char* report_paper_name(ReportPaper p) { return p == ReportPaper::kA4 ? "a4" : "letter"; }

ReportAppendix parse_report_appendix(const std::string& text, const std::string& field) {
  for (const ReportAppendix a : {ReportAppendix::kVerification, ReportAppendix::kNone})
    if (text == report_appendix_name(a)) return a;
  throw InputError(field, "\"" + excerpt(text) + "\" is not an appendix; allowed: verification, none");
}

ReportPaper parse_report_paper(const std::string& text, const std::string& field) {
  for (const ReportPaper p : {ReportPaper::kA4, ReportPaper::kLetter})
    if (text == report_paper_name(p)) return p;
  throw InputError(field, "\"" + excerpt(text) + "\" is not a paper; allowed: a4, letter");
}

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
  for (const auto& t : targets)
    if (!(t.target_rad > 0.0) || !std::isfinite(t.target_rad))
      return fail("ReportOptions.targets: \"" + t.text + "\" is not allowed; allowed: a target above 0 (parse_budget_target)");
  return request.IsValid(why);
}

ReportAppendix ReportOptions::resolved_appendix() const {
  if (appendix) return *appendix;
  return inputs.source_inputs(request) ? ReportAppendix::kVerification : ReportAppendix::kNone;
}

ReportOutcome write_report(const ReportOptions& o) {
  if (std::string why; !o.IsValid(&why)) throw InputError("", why);
  const std::string& prefix = o.option_prefix;
  auto progress = [&](const std::string& line) {
    if (o.progress) o.progress(line);
  };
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
  // Chromium starts now, once, and is up by the time the page is written; its profile is a
  // throwaway folder inside the staged report.
  std::unique_ptr<ChromiumPrinter> printer;
  if (o.pdf) {
    progress("PDF: starting headless Chromium");
    printer = std::make_unique<ChromiumPrinter>(o.chromium, (build / ".chromium-profile").string(), (build / "chromium.log").string());
  }

  const BudgetRequest& request = o.request;
  const CaltimeSpectra& spectra = request.spectra;
  ReportContent content;
  content.request = request;
  content.inputs = o.inputs;
  content.appendix = o.resolved_appendix();
  content.paper = o.paper;
  content.date = today_utc();
  content.calibration = o.calibration;
  const bool appendix = content.appendix == ReportAppendix::kVerification;
  const std::string noise_label = content.inputs.noise_label(request);
  progress("budget: " + std::to_string(request.orientations.size()) + " orientations");
  content.budget = run_budget(request);
  content.targets = answer_targets(request, content.budget, o.targets);
  content.simulation_trials = appendix ? o.trials : 0;
  const bool source_inputs = content.inputs.source_inputs(request);
  const std::vector<PublishedRecord> published =
      appendix || source_inputs ? load_published(cases_dir("published"), prefix + "published") : std::vector<PublishedRecord>{};
  const std::string presets_dir = cases_dir("simulate");

  // Every group of charts (and the verification) is computed on its own thread; the simulation
  // charts wait for the verification, whose Table 5 simulations they draw.
  std::future<std::vector<VerifyOutcome>> verification;
  if (appendix)
    verification = std::async(std::launch::async, [&] {
      SimulationVerifier simulation(presets_dir);
      return verify_records(published, std::ref(simulation));
    });
  CaltimeConditions caltime;
  caltime.spec = request.spec;
  caltime.earth = request.earth;
  NavigationSummary navigation;
  std::optional<AllanAnalysis> allan;
  std::vector<std::pair<std::string, std::function<std::vector<Chart>()>>> groups = {
      {"Alignment error against alignment time",
       [&] { return alignment_time_charts(request, content.budget, source_inputs ? published : std::vector<PublishedRecord>{}, noise_label); }},
      {"One-sigma variance by contributing coefficient", [&] { return contributor_charts(content.budget, 12); }},
      {"What the calibration costs in navigation (isu navigate)", [&] { return navigation_charts(request, &navigation); }},
      {"Calibration-coefficient error against data time (Figures 2-1..2-6)",
       [&] { return calibration_time_charts(caltime, spectra, noise_label); }},
      {"Calibration plans: designed against standard (isu design-plan)",
       [&] { return plan_design_charts(request.spec, request.earth, cases_dir("plans")); }},
  };
  if (o.log)
    groups.emplace_back("Allan deviation from the log", [&] {
      allan = analyse_allan(*o.log, {}, o.calibration, o.log_start_s, o.log_end_s);
      return allan_charts(*allan);
    });
  std::vector<std::future<std::vector<Chart>>> computed;
  for (const auto& g : groups) computed.push_back(std::async(std::launch::async, g.second));
  for (std::size_t i = 0; i < groups.size(); ++i) {
    content.chart_groups.emplace_back(groups[i].first, computed[i].get());
    progress("charts: group " + std::to_string(i + 1) + " of " + std::to_string(groups.size() + (appendix && o.trials > 0)) + ", " +
             groups[i].first);
  }
  content.navigation = navigation;
  content.allan = std::move(allan);
  if (appendix) {
    content.verification = verification.get();
    progress("verification: " + std::to_string(content.verification.size()) + " records of cases/published");
    if (o.trials > 0) {
      content.appendix_chart_groups.emplace_back("Monte Carlo alignment simulation (Figures 5-3..5-13, Tables 5-1..5-4)",
                                                 simulation_charts(o.trials, presets_dir, content.verification));
      progress("charts: group " + std::to_string(groups.size() + 1) + " of " + std::to_string(groups.size() + 1) +
               ", the Section 5 simulation (" + std::to_string(o.trials) + " trials)");
    }
  }

  ReportFiles files;
  std::vector<std::string> scripts;
  for (const ChartGroups* g : {&content.chart_groups, &content.appendix_chart_groups})
    for (const auto& [heading, charts] : *g)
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
    const int total = int(scripts.size());
    run_gnuplot(gnuplot, prefix + "gnuplot", build, scripts, [&](int rendered) {
      progress("charts: " + std::to_string(rendered) + " of " + std::to_string(total) + " rendered (gnuplot)");
    });
    for (const auto& s : scripts) {
      const fs::path stem = build / fs::path(s).replace_extension("");
      for (const char* ext : {".svg", ".png"})
        if (!fs::exists(stem.string() + ext)) throw std::runtime_error("gnuplot did not write " + stem.string() + ext);
      content.chart_svgs[stem.filename().string()] = read_text(stem.string() + ".svg");
    }
  } else {
    content.note = "gnuplot (Debian package gnuplot-nox) was not found: the chart data and gnuplot scripts are written, the charts are not.";
  }
  progress("page: index.html");
  write_output((build / "index.html").string(), report_page(content));
  if (o.pdf) {
    progress(std::string("PDF: report.pdf (headless Chromium, ") + (o.paper == ReportPaper::kA4 ? "A4" : "US Letter") + ")");
    printer->print(fs::absolute(build / "index.html").string(), (build / "report.pdf").string());
    printer.reset();  // every Chromium process has ended
    fs::remove_all(build / ".chromium-profile");
    fs::remove(build / "chromium.log");
  }
  staged.commit();

  ReportOutcome out;
  out.dir = o.dir;
  out.index_html = (fs::path(o.dir) / "index.html").string();
  if (o.pdf) out.pdf = (fs::path(o.dir) / "report.pdf").string();
  out.charts = int(scripts.size());
  out.verified_records = int(content.verification.size());
  out.charts_rendered = content.charts_rendered;
  out.appendix = content.appendix;
  return out;
}

}  // namespace isu
