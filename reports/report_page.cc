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

std::string num(double v, int digits = 4) { return page_number(v, digits); }

const char* kStyle = R"(
body { font-family: sans-serif; margin: 2em auto; max-width: 1100px; color: #222; }
td.w { overflow-wrap: anywhere; text-align: left; } td.l, th.l { white-space: nowrap; } td.w, th.w { white-space: normal; }
caption { caption-side: bottom; text-align: left; font-size: 0.85em; color: #444; padding-top: 0.3em; }
.title-page { text-align: center; padding-top: 25%; }
.title-page h1 { font-size: 2em; } .title-page table { margin: 2em auto; font-size: 1em; }
.title-page td, .title-page th { border: none; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #999; margin-top: 2em; }
table { border-collapse: collapse; font-size: 0.85em; margin: 0.5em 0; }
th, td { border: 1px solid #bbb; padding: 2px 6px; text-align: right; }
th { background: #e8eef5; } td.l, th.l { text-align: left; }
tr.known td { background: #fff7e0; } tr.fail td { background: #ffd9d9; }
figure { margin: 1.5em 0; } figure img { width: 100%; max-width: 900px; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; color: #444; }
.note { background: #f3f3f3; padding: 0.5em 1em; border-left: 4px solid #3a6ea5; }
pre { background: #f7f7f7; padding: 0.5em; font-size: 0.8em; overflow-x: auto; white-space: pre-wrap; overflow-wrap: anywhere; }
@media print {
  body { margin: 0; max-width: none; font-size: 9pt; }
  table { font-size: 7.5pt; max-width: 100%; }
  figure { break-inside: avoid; margin: 0.8em 0; } figure img { width: auto; max-width: 100%; max-height: 105mm; }
  h2 { break-after: avoid; } h3 { break-after: avoid; }
  .title-page { break-after: page; }
  .appendix { break-before: page; }
  details > pre { display: block; }
  a { color: inherit; text-decoration: none; }
}
)";

void row(std::ostringstream& os, const std::string& name, const std::string& value_html) {
  os << "<tr><th class=\"l\">" << html_escape(name) << "</th><td class=\"w\">" << value_html << "</td></tr>\n";
}

// The printed page: the paper, its margins and the page numbers (CSS paged media; headless
// Chromium prints them). The title page has no number.
std::string page_style(ReportPaper paper) {
  return std::string("@page { size: ") + (paper == ReportPaper::kA4 ? "A4" : "letter") +
         "; margin: 16mm 14mm 18mm 14mm; @bottom-center { content: \"page \" counter(page) \" of \" counter(pages); "
         "font-family: sans-serif; font-size: 8pt; color: #555; } }\n@page :first { @bottom-center { content: none; } }\n";
}

void title_page(std::ostringstream& os, const ReportContent& c, const std::string& kind, const std::string& differences) {
  const auto& in = c.inputs;
  os << "<section class=\"title-page\">\n<h1>" << html_escape(kind) << "</h1>\n<p style=\"font-size:1.4em\">" << html_escape(c.request.spec.name)
     << "</p>\n<table>\n";
  row(os, "instrument", html_escape(c.request.spec.name) + (in.spec_file.empty() ? std::string(" (built-in)") : " (<code>" + html_escape(in.spec_file) + "</code>)"));
  row(os, "date", html_escape(c.date));
  row(os, "isu version", html_escape(isu_version()));
  if (!in.command_line.empty()) row(os, "command", "<code>" + html_escape(in.command_line) + "</code>");
  row(os, "appendix", c.appendix == ReportAppendix::kVerification ? std::string("the source's verification (Section 5 charts, every published record)")
                                                                   : std::string("none"));
  os << "</table>\n";
  if (!differences.empty())
    os << "<p class=\"note\" style=\"text-align:left\">A what-if report: made from " << html_escape(differences)
       << " instead of the source's inputs (all listed under Inputs). Its charts draw the source's printed points only where they "
          "do not depend on those inputs.</p>\n";
  os << "</section>\n";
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

void charts_section(std::ostringstream& os, const ReportContent& c, const ChartGroups& groups) {
  for (const auto& [heading, charts] : groups) {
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

std::string page_number(double v, int digits) { return html_escape(format_number(v, digits)); }

std::string report_page(const ReportContent& c) {
  std::ostringstream os;
  const std::string differences = c.inputs.differences(c.request);
  const std::string kind = differences.empty() ? "isu report" : "isu what-if report";
  os << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << kind << ": " << html_escape(c.request.spec.name)
     << "</title>\n<style>" << kStyle << page_style(c.paper) << "</style>\n</head>\n<body>\n";
  title_page(os, c, kind + ": " + c.request.spec.name, differences);
  os << "<p>Alignment error budget, calibration time and navigation error from <code>isu report</code> (the analysis of the 1968 "
        "NASA/ERC&ndash;Univac strapdown calibration and alignment study, Volume 2)"
     << (c.appendix == ReportAppendix::kVerification ? ", with the source's verification in the appendix" : "") << ".</p>\n";
  if (!c.note.empty()) os << "<p class=\"note\">" << html_escape(c.note) << "</p>\n";
  os << "<p><a href=\"#answers\">Answers</a> &middot; <a href=\"#inputs\">Inputs</a> &middot; <a href=\"#charts\">Charts</a>";
  if (c.appendix == ReportAppendix::kVerification) os << " &middot; <a href=\"#appendix\">Appendix: verification</a>";
  os << "</p>\n";
  answers_section(os, c);
  inputs_section(os, c);
  os << "<h2 id=\"charts\">Charts</h2>\n";
  if (!c.charts_rendered)
    os << "<p class=\"note\">The charts were not rendered (gnuplot was not found). Their data and gnuplot scripts are in "
          "data/ and charts/; run <code>gnuplot charts/*.gp</code> in this folder, then <code>isu report</code> again.</p>\n";
  charts_section(os, c, c.chart_groups);
  if (c.appendix == ReportAppendix::kVerification) {
    os << "<section class=\"appendix\">\n<h2 id=\"appendix\">Appendix: the source's verification</h2>\n<p>The source's own numbers, "
          "recomputed from its own inputs (whatever this report's): the Section 5 Monte Carlo charts and every record of "
          "cases/published. <code>isu report --appendix none</code> leaves this out.</p>\n";
    charts_section(os, c, c.appendix_chart_groups);
    verification_section(os, c);
    os << "</section>\n";
  }
  os << "</body>\n</html>\n";
  return os.str();
}

}  // namespace isu
