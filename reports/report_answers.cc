// The report's answers (docs/report.md, "The answers"): what a what-if asks, before the inputs
// and the charts: the budget with every part, the time to each target, the contributors, the
// navigation error, and the calibration and Allan results when given.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "imu_log/allan_term_text.h"
#include "models/units.h"
#include "reports/report_page.h"

namespace isu {
namespace {

std::string arcsec(double rad) { return page_number(rad / unit::kArcsec); }
std::string cell(const std::string& html, bool left = false) { return std::string(left ? "<td class=\"l\">" : "<td>") + html + "</td>"; }
// A cell of running text: it wraps, long names broken anywhere, so that the table fits the page.
std::string text_cell(const std::string& html) { return "<td class=\"w\">" + html + "</td>"; }
std::string case_cells(const BudgetResult& r) {
  return cell(html_escape(r.orientation.name), true) + cell(method_name(r.method), true);
}

// The total rotation angle of every part: the calibration (one-sigma and worst case) and, with a
// data time, the quantization (worst case and one-sigma), the noise and the combined one-sigma.
void parts_table(std::ostringstream& os, const ReportContent& c) {
  const bool dt = c.request.dt_s.has_value();
  os << "<h3>Alignment error budget by part</h3>\n<table>\n<tr><th class=\"l\">orientation</th><th class=\"l\">method</th>"
        "<th>calibration 1&sigma;</th><th>calibration worst case</th>";
  if (dt) os << "<th>quantization worst case</th><th>quantization 1&sigma;</th><th>noise 1&sigma;</th><th>combined 1&sigma;</th>";
  os << "</tr>\n";
  auto part = [](const std::optional<ErrorBlock>& b) { return b ? arcsec(b->total) : std::string("-"); };
  for (const auto& r : c.budget) {
    os << "<tr>" << case_cells(r) << cell(arcsec(r.one_sigma.total)) << cell(arcsec(r.worst_case.total));
    if (dt) {
      // A spec with no pulse output at all reads no quantization: "none", as isu budget says.
      const bool none = !c.request.spec.gyro_pulse_output && !c.request.spec.accel_pulse_output;
      os << cell(none ? "none" : part(r.quantization)) << cell(none ? "none" : part(r.quantization_one_sigma)) << cell(part(r.noise))
         << cell(part(r.combined));
    }
    os << "</tr>\n";
  }
  os << "<caption>Total rotation angle (arcsec, Chart 4-3). ";
  if (dt)
    os << "At the data time " << page_number(*c.request.dt_s / unit::kMinute) << " min. The combined one-sigma is the root sum of "
          "squares of the independent parts (their element variances add): the calibration, the quantization as a one-sigma (each "
          "readout error uniform within its bound: bound/&radic;3) and the noise, as <code>isu budget</code>'s combined. Worst cases "
          "are bounds and are not combined. &ldquo;-&rdquo;: no such part (mirror alignment reads no noise); &ldquo;none&rdquo;: "
          "the spec gives no pulse weight or resolution, so nothing is quantized.";
  else
    os << "Without a data time only the calibration part is budgeted: <code>--dt</code> adds the quantization, the noise and the "
          "combined one-sigma.";
  os << "</caption>\n</table>\n";
}

void cones_table(std::ostringstream& os, const ReportContent& c) {
  const bool dt = c.request.dt_s.has_value();
  os << "<h3>Cone angles</h3>\n<table>\n<tr><th class=\"l\">orientation</th><th class=\"l\">method</th>"
        "<th>1&sigma; up</th><th>1&sigma; east</th><th>1&sigma; north</th><th>worst up</th><th>worst east</th><th>worst north</th>";
  if (dt) os << "<th>combined up</th><th>combined east</th><th>combined north</th>";
  os << "</tr>\n";
  for (const auto& r : c.budget) {
    os << "<tr>" << case_cells(r) << cell(arcsec(r.one_sigma.cone.up)) << cell(arcsec(r.one_sigma.cone.east))
       << cell(arcsec(r.one_sigma.cone.north)) << cell(arcsec(r.worst_case.cone.up)) << cell(arcsec(r.worst_case.cone.east))
       << cell(arcsec(r.worst_case.cone.north));
    if (dt) {
      if (r.combined)
        os << cell(arcsec(r.combined->cone.up)) << cell(arcsec(r.combined->cone.east)) << cell(arcsec(r.combined->cone.north));
      else
        os << cell("-") << cell("-") << cell("-");
    }
    os << "</tr>\n";
  }
  os << "<caption>The cone angles of the U, E and N axes (arcsec, Chart 4-3): calibration one-sigma and worst case"
     << (dt ? ", and the combined one-sigma at the data time" : "") << ".</caption>\n</table>\n";
}

void targets_table(std::ostringstream& os, const ReportContent& c) {
  if (c.targets.empty()) return;
  os << "<h3>Time to each target</h3>\n<table>\n<tr><th class=\"l\">orientation</th><th class=\"l\">method</th>";
  for (const auto& t : c.targets) os << "<th class=\"w\">" << html_escape(measure_name(t.target.measure)) << " &le; " << html_escape(target_as_given(t.target)) << "</th>";
  os << "</tr>\n";
  for (std::size_t i = 0; i < c.budget.size(); ++i) {
    os << "<tr>" << case_cells(c.budget[i]);
    for (const auto& t : c.targets)
      os << text_cell(i < t.answers.size() ? html_escape(target_answer_text(c.budget[i], t.target, t.answers[i], unit::kArcsec, "arcsec", "%.2f")) : "-");
    os << "</tr>\n";
  }
  os << "<caption>The shortest data time at which the combined one-sigma meets each target (isu budget --target).</caption>\n</table>\n";
}

void contributors_table(std::ostringstream& os, const ReportContent& c) {
  os << "<h3>Largest contributors</h3>\n<table>\n<tr><th class=\"l\">orientation</th><th class=\"l\">method</th>"
        "<th class=\"w\">share of the calibration one-sigma variance of the total rotation</th></tr>\n";
  for (const auto& r : c.budget) {
    std::string list;
    for (std::size_t i = 0; i < std::min<std::size_t>(3, r.one_sigma.contributors.size()); ++i)
      list += (i ? ", " : "") + html_escape(std::string(r.one_sigma.contributors[i].name)) + " " +
              page_number(100.0 * r.one_sigma.contributors[i].total, 3) + "%";
    os << "<tr>" << case_cells(r) << text_cell(list.empty() ? "none (all one-sigmas are zero)" : list) << "</tr>\n";
  }
  os << "<caption>The three largest, with their share; the charts below show twelve.</caption>\n</table>\n";
}

void navigation_answer(std::ostringstream& os, const ReportContent& c) {
  if (!c.navigation) return;
  const NavigationSummary& n = *c.navigation;
  os << "<h3>Navigation error</h3>\n<table>\n<tr><th class=\"l\">start</th><th>horizontal position 1&sigma; after "
     << page_number(n.duration_s / unit::kMinute) << " min (m)</th></tr>\n"
     << "<tr>" << cell("aligned (the alignment's own attitude error)", true) << cell(page_number(n.aligned_m)) << "</tr>\n"
     << "<tr>" << cell("independent (the same attitude error, uncorrelated)", true) << cell(page_number(n.independent_m)) << "</tr>\n"
     << "<tr>" << cell("perfect attitude", true) << cell(page_number(n.perfect_m)) << "</tr>\n<caption>Free-inertial after gyrocompassing "
     << "in orientation " << html_escape(n.orientation) << " (isu navigate). Largest sources of the aligned start's variance: ";
  for (std::size_t i = 0; i < n.contributors.size(); ++i)
    os << (i ? ", " : "") << html_escape(n.contributors[i].first) << " " << page_number(100.0 * n.contributors[i].second, 3) << "%";
  os << ".</caption>\n</table>\n";
}

void calibration_answer(std::ostringstream& os, const ReportContent& c) {
  if (!c.calibration) return;
  const RawToPhysical& k = *c.calibration;
  os << "<h3>The log's calibration</h3>\n<p>From <code>" << html_escape(k.source) << "</code>" << (k.frame.empty() ? "" : ", " + html_escape(k.frame))
     << ": physical = matrix (raw &minus; bias).</p>\n<table>\n<tr><th class=\"l\">triad</th><th>matrix row 1</th><th>matrix row 2</th>"
        "<th>matrix row 3</th><th>bias (raw)</th></tr>\n";
  auto triad = [&](const char* name, const Eigen::Matrix3d& m, const Eigen::Vector3d& b, const std::string& raw) {
      os << "<tr>" << text_cell(std::string(name) + (raw.empty() ? "" : " (raw: " + html_escape(raw) + ")"));
    for (int i = 0; i < 3; ++i) os << cell(page_number(m(i, 0), 6) + " " + page_number(m(i, 1), 6) + " " + page_number(m(i, 2), 6));
    os << cell(page_number(b[0], 6) + " " + page_number(b[1], 6) + " " + page_number(b[2], 6)) << "</tr>\n";
  };
  triad("gyros", k.gyro_matrix, k.gyro_bias, k.gyro_raw_unit);
  triad("accelerometers", k.accel_matrix, k.accel_bias, k.accel_raw_unit);
  os << "</table>\n";
}

void allan_answer(std::ostringstream& os, const ReportContent& c) {
  if (!c.allan) return;
  const AllanAnalysis& a = *c.allan;
  os << "<h3>Allan deviation of the log: the fitted IEEE Std 952 terms</h3>\n<table>\n<tr><th class=\"l\">channel</th>"
        "<th>quantization</th><th>random walk</th><th>bias instability</th><th>rate random walk</th><th>rate ramp</th></tr>\n";
  std::string notes;
  for (const auto& ch : a.channels) {
    os << "<tr>" << cell(html_escape(ch.name), true);
    for (const auto& t : ch.fit.terms) {
      os << cell(html_escape(allan_term_text(ch, t, a.tau0_s)));
      if (t.fitted && !t.resolved) notes += "<li>" + html_escape(ch.name + " " + t.name + ": " + t.note) + "</li>";
    }
    os << "</tr>\n";
  }
  os << "<caption>One-sigma; &ldquo;-&rdquo;: not in the fit. " << page_number(a.duration_s) << " s of " << html_escape(a.source)
     << " at " << page_number(a.tau0_s) << " s per sample.</caption>\n</table>\n";
  if (!notes.empty()) os << "<ul>" << notes << "</ul>\n";
}

}  // namespace

void answers_section(std::ostringstream& os, const ReportContent& c) {
  os << "<h2 id=\"answers\">Answers</h2>\n";
  parts_table(os, c);
  cones_table(os, c);
  targets_table(os, c);
  contributors_table(os, c);
  navigation_answer(os, c);
  calibration_answer(os, c);
  allan_answer(os, c);
}

}  // namespace isu
