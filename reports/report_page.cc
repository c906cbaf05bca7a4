#include "reports/report_page.h"

#include <cmath>
#include <sstream>
#include <nlohmann/json.hpp>

#include "models/instrument_spec.h"
#include "models/units.h"
#include "models/version.h"
#include "reports/report_charts.h"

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

void row(std::ostringstream& os, const std::string& name, const std::string& value_html) {
  os << "<tr><th class=\"l\">" << html_escape(name) << "</th><td class=\"l\">" << value_html << "</td></tr>\n";
}

void inputs_section(std::ostringstream& os, const ReportContent& c) {
  const auto& r = c.request;
  const ReportInputs& in = c.inputs;
  auto file_or = [](const std::string& file, const std::string& builtin) {
    return file.empty() ? html_escape(builtin) : "<code>" + html_escape(file) + "</code>";
  };
  os << "<h2 id=\"inputs\">Inputs</h2>\n<p>Everything this report was made from.</p>\n<table>\n";
  row(os, "isu version", html_escape(isu_version()));
  if (!in.command_line.empty()) row(os, "command", "<code>" + html_escape(in.command_line) + "</code>");
  row(os, "instrument spec", file_or(in.spec_file, "built-in: the source's Chart 6-10 one-sigmas") + " (" + html_escape(r.spec.name) + ")");
  if (in.sets.empty()) row(os, "--set", "none");
  for (const auto& s : in.sets) row(os, "--set", "<code>" + html_escape(s) + "</code>");
  row(os, "spectra", file_or(in.spectra_file, "built-in: the source's Appendix A spectra (Tables A-1..A-3)"));
  row(os, "instrument and laboratory noise", html_escape(in.noise_label(r)));
  row(os, "latitude", num(r.earth.latitude_rad / unit::kDeg) + " deg");
  row(os, "earth rate", num(r.earth.earth_rate_rad_s / unit::kDegPerHour) + " deg/h");
  row(os, "gravity", num(r.earth.gravity_m_s2, 6) + " m/s^2");
  row(os, "aids", html_escape(aids_to_string(r.aids)));
  row(os, "bubble-level model", html_escape(bubble_name(r.bubble)));
  row(os, "data time of the budget (quantization)",
      r.dt_s ? num(*r.dt_s / unit::kMinute) + " min" : std::string("not set (the alignment-time charts sweep it)"));
  const auto cal = calibration_data_times_min();
  const auto align = alignment_times_s();
  row(os, "data times of Figures 2-1..2-6", num(cal.front()) + " to " + num(cal.back()) + " min, " + std::to_string(cal.size()) + " points");
  row(os, "alignment times of the alignment-time charts", num(align.front() / unit::kMinute) + " to " + num(align.back() / unit::kMinute) +
                                                             " min, " + std::to_string(align.size()) + " points, log-spaced");
  if (!in.log_file.empty()) row(os, "log (Allan deviation)", "<code>" + html_escape(in.log_file) + "</code>");
  if (!in.calibration_file.empty()) row(os, "calibration of the log", "<code>" + html_escape(in.calibration_file) + "</code>");
  if (c.simulation_trials > 0)
    row(os, "simulation", std::to_string(c.simulation_trials) +
                              " trials per configuration of the source's Section 5 presets (cases/simulate); they do not use this report's spec");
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
  const VerifyCounts n = count_outcomes(c.verification);
  const int reproduce = n.reproduce, readings = n.readings, known = n.known, failed = n.failed;
  os << "<h2 id=\"verification\">Verification against the source's published numbers</h2>\n<p>" << c.verification.size()
     << " records (cases/published): <b>" << reproduce << " reproduce</b>, " << readings
     << " readings (the printed value is isu's reading of illegible text: they agree by construction), " << known
     << " known discrepancies (isu follows the math; "
     << "each record says why), " << failed << " failed. Hover a row for its reason. The records are recomputed from the "
        "source's own inputs, whatever this report's.</p>\n<table>\n"
     << "<tr><th class=\"l\">record</th><th class=\"l\">chart</th><th>printed</th><th>isu</th><th>difference</th>"
        "<th>tolerance or range</th><th class=\"l\">status</th></tr>\n";
  for (const auto& o : c.verification) {
    const std::string cls = !o.ok ? "fail" : o.record.status == "reproduces" ? "" : "known";
    // Appended rather than `"[" + s`, on which GCC 12 warns falsely (-Wrestrict).
    std::string tol = o.ranged ? std::string(1, '[') : num(o.record.tolerance, 3);
    if (o.ranged) tol.append(num(o.low, 3)).append(", ").append(num(o.high, 3)).append("]");
    os << "<tr class=\"" << cls << "\" title=\"" << html_escape(o.record.reading.empty() ? o.record.reason : std::string("reading: ").append(o.record.reading)) << "\"><td class=\"l\">" << html_escape(o.record.id)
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
      const auto svg = c.chart_svgs.find(ch.name);
      if (svg != c.chart_svgs.end())
        os << "<img src=\"data:image/svg+xml;base64," << base64(svg->second) << "\" alt=\"" << html_escape(ch.title) << "\">\n";
      os << "<figcaption>" << html_escape(ch.title) << (ch.caption.empty() ? "" : ". " + html_escape(ch.caption)) << " ";
      if (c.charts_rendered)
        os << "<a href=\"charts/" << html_escape(ch.name) << ".svg\">SVG</a> &middot; <a href=\"charts/" << html_escape(ch.name)
           << ".png\">PNG</a> &middot; ";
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

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const unsigned v = unsigned((unsigned char)bytes[i]) << 16 | unsigned((unsigned char)bytes[i + 1]) << 8 | (unsigned char)bytes[i + 2];
    for (int s = 18; s >= 0; s -= 6) out += k[v >> s & 63];
  }
  if (const std::size_t rest = bytes.size() - i; rest > 0) {
    const unsigned v = unsigned((unsigned char)bytes[i]) << 16 | (rest == 2 ? unsigned((unsigned char)bytes[i + 1]) << 8 : 0u);
    out += k[v >> 18 & 63];
    out += k[v >> 12 & 63];
    out += rest == 2 ? k[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

std::string report_page(const ReportContent& c) {
  std::ostringstream os;
  const std::string differences = c.inputs.differences(c.request);
  const std::string kind = differences.empty() ? "isu report: " : "isu what-if report: ";
  os << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << kind << html_escape(c.request.spec.name)
     << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n"
     << "<h1>" << kind << html_escape(c.request.spec.name) << "</h1>\n";
  if (!differences.empty())
    os << "<p class=\"note\">A what-if report: made from " << html_escape(differences)
       << " instead of the source's inputs (all listed under Inputs). Its charts draw the source's printed points only where they "
          "do not depend on those inputs.</p>\n";
  os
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
