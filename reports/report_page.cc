#include "reports/report_page.h"

#include <cmath>
#include <sstream>

#include "models/instrument_spec.h"
#include "models/units.h"

namespace isu {
namespace {

std::string num(double v, int digits = 4) { return html_escape(format_number(v, digits)); }

const char* kStyle = R"(
body { font-family: sans-serif; margin: 2em auto; max-width: 1100px; color: #222; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #999; margin-top: 2em; }
table { border-collapse: collapse; font-size: 0.85em; margin: 0.5em 0; }
th, td { border: 1px solid #bbb; padding: 2px 6px; text-align: right; }
th { background: #e8eef5; } td.l, th.l { text-align: left; }
tr.known td { background: #fff7e0; } tr.fail td { background: #ffd9d9; }
figure { margin: 1.5em 0; } figure img { width: 100%; max-width: 900px; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; color: #444; }
.note { background: #f3f3f3; padding: 0.5em 1em; border-left: 4px solid #3a6ea5; }
pre { background: #f7f7f7; padding: 0.5em; font-size: 0.8em; overflow-x: auto; }
)";

void inputs_section(std::ostringstream& os, const ReportContent& c) {
  const auto& r = c.request;
  os << "<h2 id=\"inputs\">Inputs</h2>\n<table>\n"
     << "<tr><th class=\"l\">instrument spec</th><td class=\"l\">" << html_escape(r.spec.name) << "</td></tr>\n"
     << "<tr><th class=\"l\">latitude</th><td class=\"l\">" << num(r.earth.latitude_rad / unit::kDeg) << " deg</td></tr>\n"
     << "<tr><th class=\"l\">earth rate</th><td class=\"l\">" << num(r.earth.earth_rate_rad_s / unit::kDegPerHour) << " deg/h</td></tr>\n"
     << "<tr><th class=\"l\">gravity</th><td class=\"l\">" << num(r.earth.gravity_m_s2, 6) << " m/s^2</td></tr>\n"
     << "<tr><th class=\"l\">aids</th><td class=\"l\">" << html_escape(aids_to_string(r.aids)) << "</td></tr>\n"
     << "<tr><th class=\"l\">data time (quantization)</th><td class=\"l\">"
     << (r.dt_s ? num(*r.dt_s / unit::kMinute) + " min" : std::string("not set (the alignment-time charts sweep it)")) << "</td></tr>\n";
  if (c.simulation_trials > 0)
    os << "<tr><th class=\"l\">simulation trials per configuration</th><td class=\"l\">" << c.simulation_trials << "</td></tr>\n";
  os << "</table>\n<details><summary>The instrument spec (isu.instrument/1)</summary><pre>"
     << html_escape(spec_to_json(r.spec).dump(2)) << "</pre></details>\n";
}

void budget_section(std::ostringstream& os, const ReportContent& c) {
  os << "<h2 id=\"budget\">Alignment error budget</h2>\n"
     << "<p>One-sigma from the calibration one-sigmas (J &Sigma; J<sup>T</sup>), worst case from the bounds; arcsec. "
        "Cone angles of U, E, N and the total rotation angle (Chart 4-3).</p>\n<table>\n"
     << "<tr><th class=\"l\">orientation</th><th class=\"l\">method</th><th>1&sigma; up</th><th>1&sigma; east</th><th>1&sigma; north</th>"
        "<th>1&sigma; total</th><th>worst up</th><th>worst east</th><th>worst north</th><th>worst total</th>"
     << (c.request.dt_s ? "<th>quantization total</th>" : "") << "<th class=\"l\">largest contributors (share of the one-sigma variance)</th></tr>\n";
  for (const auto& r : c.budget) {
    auto a = [](double rad) { return num(rad / unit::kArcsec); };
    os << "<tr><td class=\"l\">" << html_escape(r.orientation.name) << "</td><td class=\"l\">" << method_name(r.method) << "</td><td>"
       << a(r.one_sigma.cone.up) << "</td><td>" << a(r.one_sigma.cone.east) << "</td><td>" << a(r.one_sigma.cone.north) << "</td><td>"
       << a(r.one_sigma.total) << "</td><td>" << a(r.worst_case.cone.up) << "</td><td>" << a(r.worst_case.cone.east) << "</td><td>"
       << a(r.worst_case.cone.north) << "</td><td>" << a(r.worst_case.total) << "</td>";
    if (c.request.dt_s) os << "<td>" << (r.quantization ? a(r.quantization->total) : std::string("-")) << "</td>";
    os << "<td class=\"l\">";
    for (std::size_t i = 0; i < std::min<std::size_t>(3, r.one_sigma.contributors.size()); ++i)
      os << (i ? ", " : "") << html_escape(std::string(r.one_sigma.contributors[i].name)) << " " << num(100.0 * r.one_sigma.contributors[i].total, 3) << "%";
    os << "</td></tr>\n";
  }
  os << "</table>\n";
}

void verification_section(std::ostringstream& os, const ReportContent& c) {
  int reproduce = 0, known = 0, failed = 0;
  for (const auto& o : c.verification) {
    failed += !o.ok;
    reproduce += o.ok && o.record.status == "reproduces";
    known += o.ok && o.record.status != "reproduces";
  }
  os << "<h2 id=\"verification\">Verification against the source's published numbers</h2>\n<p>" << c.verification.size()
     << " records (cases/published): <b>" << reproduce << " reproduce</b>, " << known << " known discrepancies (isu follows the math; "
     << "each record says why), " << failed << " failed. Hover a row for its reason.</p>\n<table>\n"
     << "<tr><th class=\"l\">record</th><th class=\"l\">chart</th><th>printed</th><th>isu</th><th>difference</th>"
        "<th>tolerance or range</th><th class=\"l\">status</th></tr>\n";
  for (const auto& o : c.verification) {
    const std::string cls = !o.ok ? "fail" : o.record.status == "reproduces" ? "" : "known";
    // Appended rather than `"[" + s`, on which GCC 12 warns falsely (-Wrestrict).
    std::string tol = o.ranged ? std::string(1, '[') : num(o.record.tolerance, 3);
    if (o.ranged) tol.append(num(o.low, 3)).append(", ").append(num(o.high, 3)).append("]");
    os << "<tr class=\"" << cls << "\" title=\"" << html_escape(o.record.reason) << "\"><td class=\"l\">" << html_escape(o.record.id)
       << "</td><td class=\"l\">" << html_escape(o.record.chart) << "</td><td>" << num(o.record.printed, 6) << "</td><td>"
       << num(o.ours, 6) << "</td><td>" << num(o.difference, 3) << "</td><td>" << tol << "</td><td class=\"l\">"
       << html_escape(o.ok ? o.record.status : "FAILED (" + o.record.status + ")") << "</td></tr>\n";
  }
  os << "</table>\n";
}

void charts_section(std::ostringstream& os, const ReportContent& c) {
  os << "<h2 id=\"charts\">Charts</h2>\n";
  if (!c.charts_rendered)
    os << "<p class=\"note\">The charts were not rendered (gnuplot was not found). Their data and gnuplot scripts are in "
          "data/ and charts/; run <code>gnuplot charts/*.gp</code> in this folder, then <code>isu report</code> again.</p>\n";
  for (const auto& [heading, charts] : c.chart_groups) {
    os << "<h3>" << html_escape(heading) << "</h3>\n";
    for (const auto& ch : charts) {
      os << "<figure id=\"" << html_escape(ch.name) << "\">\n";
      if (c.charts_rendered) os << "<img src=\"charts/" << html_escape(ch.name) << ".svg\" alt=\"" << html_escape(ch.title) << "\">\n";
      os << "<figcaption>" << html_escape(ch.title) << (ch.caption.empty() ? "" : ". " + html_escape(ch.caption)) << " ";
      if (c.charts_rendered) os << "<a href=\"charts/" << html_escape(ch.name) << ".png\">PNG</a> &middot; ";
      os << "<a href=\"data/" << html_escape(ch.name) << ".dat\">data</a> &middot; <a href=\"charts/" << html_escape(ch.name)
         << ".gp\">gnuplot script</a></figcaption>\n</figure>\n";
    }
  }
}

}  // namespace

std::string html_escape(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += ch;
    }
  }
  return out;
}

std::string report_page(const ReportContent& c) {
  std::ostringstream os;
  os << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>isu report: " << html_escape(c.request.spec.name)
     << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n"
     << "<h1>isu report: " << html_escape(c.request.spec.name) << "</h1>\n"
     << "<p>Alignment error budget, calibration time, Monte Carlo simulation and verification, from <code>isu report</code> "
        "(the analysis of the 1968 NASA/ERC&ndash;Univac strapdown calibration and alignment study, Volume 2).</p>\n";
  if (!c.note.empty()) os << "<p class=\"note\">" << html_escape(c.note) << "</p>\n";
  os << "<p><a href=\"#inputs\">Inputs</a> &middot; <a href=\"#budget\">Budget</a> &middot; <a href=\"#verification\">Verification</a>"
        " &middot; <a href=\"#charts\">Charts</a></p>\n";
  inputs_section(os, c);
  budget_section(os, c);
  charts_section(os, c);
  verification_section(os, c);
  os << "</body>\n</html>\n";
  return os.str();
}

}  // namespace isu
