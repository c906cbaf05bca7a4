// The report's verification appendix (docs/report.md): every record of cases/published,
// recomputed from the source's own inputs, with its status and reason.
#include <sstream>
#include <string>

#include "reports/report_page.h"

namespace isu {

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
    std::string tol = o.ranged ? std::string(1, '[') : page_number(o.record.tolerance, 3);
    if (o.ranged) tol.append(page_number(o.low, 3)).append(", ").append(page_number(o.high, 3)).append("]");
    os << "<tr class=\"" << cls << "\" title=\"" << html_escape(o.record.reading.empty() ? o.record.reason : std::string("reading: ").append(o.record.reading)) << "\"><td class=\"w\">" << html_escape(o.record.id)
       << "</td><td class=\"w\">" << html_escape(o.record.chart) << "</td><td>" << page_number(o.record.printed, 6) << "</td><td>"
       << page_number(o.ours, 6) << "</td><td>" << page_number(o.difference, 3) << "</td><td>" << tol << "</td><td class=\"w\">"
       << html_escape(o.ok ? o.record.status : "FAILED (" + o.record.status + ")") << "</td></tr>\n";
  }
  os << "</table>\n";
}

}  // namespace isu
