#include "reports/external_programs.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "models/input_error.h"
#include "reports/child_process.h"

namespace isu {

std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

bool program_exists(const std::string& program) {
  if (program == "none") return false;
  return std::system(("command -v " + shell_quoted(program) + " >/dev/null 2>&1").c_str()) == 0;
}

std::string render_gnuplot_svg(const std::string& script, const std::string& field) {
  if (!program_exists("gnuplot"))
    throw InputError(field, "gnuplot was not found; allowed: install gnuplot (Debian's gnuplot-nox), or leave out --plot");
  char dir_template[] = "/tmp/isu-plot-XXXXXX";
  const char* dir = mkdtemp(dir_template);
  if (!dir) throw InputError(field, "no temporary folder for gnuplot (" + std::string(std::strerror(errno)) + ")");
  const std::string base = dir;
  {
    std::ofstream(base + "/chart.gp") << script;
  }
  ChildRun run;  // under a keeper: nothing gnuplot starts outlives it (reports/child_process.h)
  run.argv = {"gnuplot", base + "/chart.gp"};
  run.stdout_path = base + "/chart.svg";
  run.stderr_path = base + "/gnuplot.log";
  const int rc = run_child(run);
  std::ifstream in(base + "/chart.svg", std::ios::binary);
  const std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ifstream log_in(base + "/gnuplot.log");
  const std::string log((std::istreambuf_iterator<char>(log_in)), std::istreambuf_iterator<char>());
  std::error_code ec;
  std::filesystem::remove_all(base, ec);
  if (rc != 0 || svg.find("<svg") == std::string::npos)
    throw InputError(field, "gnuplot did not draw the chart: " + excerpt(log) + "; allowed: a working gnuplot (Debian's gnuplot-nox)");
  return svg;
}

}  // namespace isu
