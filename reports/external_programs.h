#pragma once
// The programs a report runs (gnuplot for the charts, headless Chromium for the PDF), found and
// called through /bin/sh.
#include <string>

namespace isu {

// A path or word single-quoted for /bin/sh (report's gnuplot runs, allan --plot).
std::string shell_quoted(const std::string& s);
// Whether /bin/sh finds `program` ("none" never is): gnuplot, chromium.
bool program_exists(const std::string& program);

}  // namespace isu
