#pragma once
// The programs a report runs (gnuplot for the charts, headless Chromium for the PDF), found and
// called through /bin/sh.
#include <string>

namespace isu {

// A path or word single-quoted for /bin/sh (report's gnuplot runs, allan --plot).
std::string shell_quoted(const std::string& s);
// Whether /bin/sh finds `program` ("none" never is): gnuplot, chromium.
bool program_exists(const std::string& program);
// The SVG gnuplot draws from a self-contained script (gnuplot_svg_script, the data inline): the chart
// of allan --plot and allocate --plot. InputError naming `field` when gnuplot is missing or fails.
std::string render_gnuplot_svg(const std::string& script, const std::string& field);

}  // namespace isu
