#pragma once
// A report chart as data: titled axes with quantities and units, log scales where wanted, and
// series (lines, or points for the source's published values), or labelled bars. It is
// written as a data file (data/NAME.dat, one gnuplot index per series) and a gnuplot script
// (charts/NAME.gp) that draws charts/NAME.svg and charts/NAME.png.
#include <utility>
#include <string>
#include <vector>

namespace isu {

struct Series {
  std::string title;
  std::vector<double> x, y;
  bool points = false;  // markers only: published values
  int color = 0;        // 0: gnuplot's own sequence; 1..: one colour of isu's palette (a channel's data, band and fit share it)
  bool dashed = false;  // a guide (a slope), not data
  // A band (a confidence interval): drawn between low and high at x, filled and transparent; y unused.
  std::vector<double> low{}, high{};
  bool is_band() const { return !low.empty(); }
};

// A text at a point of the chart (a value read off a curve).
struct ChartLabel {
  double x = 0.0, y = 0.0;
  std::string text;
  bool right = false;  // the text ends at the point (near the chart's right edge)
};

struct Chart {
  std::string name;  // file stem
  std::string title, xlabel, ylabel, caption;
  bool logx = false, logy = false;
  bool x_from_zero = false, y_from_zero = false;  // linear axes that start at 0, as the source draws them
  double x_min = 0.0, x_max = 0.0;  // > 0: the log x axis spans these (use_log_x_where_it_spans_decades)
  std::vector<Series> series;
  std::vector<ChartLabel> labels;
  // Bars (a breakdown): one value per label; `series` is then empty.
  std::vector<std::string> bar_labels;
  std::vector<double> bar_values;

  bool is_bars() const { return !bar_labels.empty(); }
};

// Where the chart's positive x values span more than two decades, draws x on a log axis
// that shows at most `decades` decades below the largest value, and says in the caption which
// series lie wholly below that range or are zero (a log axis cannot show them).
void use_log_x_where_it_spans_decades(Chart& chart, double decades);

// The data file's text: "# title" then "x y" rows per series, two blank lines between
// series (gnuplot's index). Non-finite or non-positive-on-log points are left out.
std::string chart_data(const Chart& chart);
// The gnuplot script, run from the report folder.
std::string gnuplot_script(const Chart& chart);
// One self-contained SVG script for charts side by side (a multiplot, one row each), the data
// inline, written to standard output: `isu allan --plot`.
std::string gnuplot_svg_script(const std::vector<Chart>& charts);

// The files of a report, relative path -> contents; the command writes them (atomically).
using ReportFiles = std::vector<std::pair<std::string, std::string>>;

// Adds data/NAME.dat and charts/NAME.gp.
void add_chart_files(const Chart& chart, ReportFiles& files);

}  // namespace isu
