#include "reports/chart.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "models/units.h"


namespace isu {
namespace {

// Single quotes delimit gnuplot strings; a quote inside is doubled.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

bool plottable(const Chart& c, double x, double y) {
  if (!std::isfinite(x) || !std::isfinite(y)) return false;
  if (c.logx && x <= 0) return false;
  if (c.logy && y <= 0) return false;
  return true;
}

// One series' rows: "x y", or "x low high" for a band.
std::string series_rows(const Chart& c, const Series& s) {
  std::ostringstream os;
  os.precision(10);
  bool any = false;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (s.is_band()) {
      if (i < s.low.size() && i < s.high.size() && plottable(c, s.x[i], s.low[i]) && plottable(c, s.x[i], s.high[i])) {
        os << s.x[i] << " " << s.low[i] << " " << s.high[i] << "\n";
        any = true;
      }
    } else if (plottable(c, s.x[i], s.y[i])) {
      os << s.x[i] << " " << s.y[i] << "\n";
      any = true;
    }
  }
  if (!any) os << (s.is_band() ? "NaN NaN NaN\n" : "NaN NaN\n");  // keeps the index numbering; gnuplot skips it
  return os.str();
}

// isu's palette: a colour a channel keeps across its band, its data and its fit.
const char* palette(int k) {
  static const char* colors[] = {"#1f5fa8", "#c0392b", "#2e8b57", "#8e44ad", "#d35400", "#16a085", "#7f8c8d"};
  return colors[(k - 1) % 7];
}

// The plot clause of one series: how it is drawn and titled.
std::string series_style(const Series& s) {
  std::string st;
  if (s.is_band()) st = "using 1:2:3 with filledcurves fs transparent solid 0.18 noborder";
  else if (s.points) st = "using 1:2 with points pt 7 ps 1.0";
  else st = std::string("using 1:2 with lines lw ") + (s.dashed ? "1.2 dt 2" : "2");
  if (s.color > 0) st += std::string(" lc rgb '") + palette(s.color) + "'";
  else if (s.dashed) st += " lc rgb '#888888'";
  return st;
}

// The chart's settings before its plot command (title, axes, labels): shared by both scripts.
std::string chart_settings(const Chart& c) {
  std::ostringstream os;
  os << "set title " << quoted(c.title) << " noenhanced\n"
     << "set xlabel " << quoted(c.xlabel) << " noenhanced\n"
     << "set ylabel " << quoted(c.ylabel) << " noenhanced\n"
     << "set grid\n"
     << "set key below horizontal maxcols 2 noenhanced font ',10'\nset autoscale xfix\n";
  if (c.x_from_zero) os << "set xrange [0:*]\n";
  if (c.y_from_zero) os << "set yrange [0:*]\n";
  if (c.logx) os << "set logscale x\n";
  if (c.logx && c.x_min > 0)
    os << "set xrange [" << format_number(c.x_min * 0.999, 3) << ":" << format_number(c.x_max * 1.6, 3) << "]\nset format x '10^{%L}'\n";
  if (c.logy) os << "set logscale y\n";
  os << "unset label\n";
  for (std::size_t i = 0; i < c.labels.size(); ++i)
    os << "set label " << i + 1 << " " << quoted(c.labels[i].text) << " at " << c.labels[i].x << "," << c.labels[i].y
       << (c.labels[i].right ? " right point pt 6 ps 1.5 offset -1,1" : " point pt 6 ps 1.5 offset 1,1") << " noenhanced font ',10'\n";
  return os.str();
}

}  // namespace

void use_log_x_where_it_spans_decades(Chart& c, double decades) {
  double lo = INFINITY, hi = 0.0;
  for (const auto& s : c.series)
    for (const double x : s.x)
      if (std::isfinite(x) && x > 0) lo = std::min(lo, x), hi = std::max(hi, x);
  if (!(hi > 0) || hi / lo <= 100.0) return;  // a linear axis shows it
  c.logx = true;
  c.x_from_zero = false;
  c.x_min = std::max(lo, hi * std::pow(10.0, -decades));
  c.x_max = hi;
  std::string below;
  for (const auto& s : c.series) {
    double top = 0.0;
    for (const double x : s.x)
      if (std::isfinite(x)) top = std::max(top, x);
    if (top >= c.x_min) continue;
    below += (below.empty() ? "" : "; ") + s.title + (top > 0 ? " (at most " + format_number(top, 3) + ")" : " (zero)");
  }
  if (!below.empty())
    c.caption += (c.caption.empty() ? "" : " ") + std::string("Below the plotted range (from ") + format_number(c.x_min, 3) +
                 ") and not drawn: " + below + ".";
}

std::string chart_data(const Chart& c) {
  std::ostringstream os;
  os.precision(10);
  os << "# " << c.title << "\n# x: " << c.xlabel << "\n# y: " << c.ylabel << "\n";
  if (c.is_bars()) {
    os << "# index label value\n";
    for (std::size_t i = 0; i < c.bar_labels.size(); ++i) os << i << " \"" << c.bar_labels[i] << "\" " << c.bar_values[i] << "\n";
    return os.str();
  }
  for (std::size_t s = 0; s < c.series.size(); ++s) {
    if (s > 0) os << "\n\n";
    os << "# series " << s << ": " << c.series[s].title << "\n";
    os << series_rows(c, c.series[s]);
  }
  return os.str();
}

std::string gnuplot_script(const Chart& c) {
  std::ostringstream os;
  const std::string data = quoted("data/" + c.name + ".dat");
  os << "# " << c.title << " (written by isu report; run from the report folder: gnuplot charts/" << c.name << ".gp)\n"
     << "reset\n"
     << "set encoding utf8\n"
     << chart_settings(c);
  std::ostringstream plot;
  if (c.is_bars()) {
    os << "set style fill solid 0.7 border -1\nset boxwidth 0.7\nset yrange [0:*]\n"
       << "set xtics rotate by 45 right noenhanced font ',9'\nset bmargin 12\nset lmargin 18\nset key inside top right\n";
    plot << "plot " << data << " using 1:3:xtic(2) with boxes lc rgb '#3a6ea5' title " << quoted(c.ylabel) << "\n";
  } else {
    plot << "plot ";
    for (std::size_t s = 0; s < c.series.size(); ++s) {
      if (s > 0) plot << ", \\\n     ";
      plot << data << " index " << s << " " << series_style(c.series[s]) << " title " << quoted(c.series[s].title);
    }
    plot << "\n";
  }
  os << "set terminal svg size 900,620 dynamic background rgb 'white' font 'sans,12'\n"
     << "set output " << quoted("charts/" + c.name + ".svg") << "\n"
     << plot.str()
     << "set terminal pngcairo size 900,620 background rgb 'white' font 'sans,10'\n"
     << "set output " << quoted("charts/" + c.name + ".png") << "\n"
     << plot.str() << "unset output\n";
  return os.str();
}

std::string gnuplot_svg_script(const std::vector<Chart>& charts) {
  std::ostringstream os;
  os << "# written by isu; gnuplot this > chart.svg\nreset\nset encoding utf8\n"
     << "set terminal svg size 900," << 640 * std::max<std::size_t>(1, charts.size()) << " dynamic background rgb 'white' font 'sans,12'\n"
     << "set output\n";
  for (std::size_t k = 0; k < charts.size(); ++k)
    for (std::size_t s = 0; s < charts[k].series.size(); ++s)
      os << "$d" << k << "_" << s << " << EOD\n" << series_rows(charts[k], charts[k].series[s]) << "EOD\n";
  if (charts.size() > 1) os << "set multiplot layout " << charts.size() << ",1\n";
  for (std::size_t k = 0; k < charts.size(); ++k) {
    const Chart& c = charts[k];
    os << "unset logscale\n" << chart_settings(c) << "plot ";
    for (std::size_t s = 0; s < c.series.size(); ++s)
      os << (s ? ", \\\n     " : "") << "$d" << k << "_" << s << " " << series_style(c.series[s]) << " title " << quoted(c.series[s].title);
    os << "\n";
  }
  if (charts.size() > 1) os << "unset multiplot\n";
  return os.str();
}

void add_chart_files(const Chart& c, ReportFiles& files) {
  files.emplace_back("data/" + c.name + ".dat", chart_data(c));
  files.emplace_back("charts/" + c.name + ".gp", gnuplot_script(c));
}

}  // namespace isu
