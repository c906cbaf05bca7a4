#include "reports/report_charts.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "models/units.h"
#include "simulate/simulation.h"

namespace isu {
namespace {

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(a + (b - a) * i / (n - 1));
  return v;
}

std::vector<double> logspace(double a, double b, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(a * std::pow(b / a, double(i) / (n - 1)));
  return v;
}

std::string case_label(const std::string& orientation) {
  static const std::map<std::string, std::string> roman = {{"case1", "I"}, {"case2", "II"}, {"case3", "III"}, {"case4", "IV"}};
  const auto it = roman.find(orientation);
  return it == roman.end() ? orientation : orientation + " (" + it->second + ")";
}

}  // namespace

std::vector<double> calibration_data_times_min() { return linspace(5.0, 60.0, 56); }

std::vector<Chart> calibration_time_charts(const CaltimeConditions& c, const CaltimeSpectra& s, const std::string& noise_label) {
  // The source's axes: the coefficient error across, the data time (minutes) up.
  const std::vector<double> minutes = calibration_data_times_min();
  std::vector<double> dt;
  for (double m : minutes) dt.push_back(m * unit::kMinute);
  struct Figure {
    const char* name;
    const char* title;
    Sensor sensor;
    int term;  // 1..4
    bool bubble;
    const char* xlabel;
  };
  const Figure figures[] = {
      {"fig2-1", "Figure 2-1. Gyro bias error against data time", Sensor::kGyro, 1, false, "beta1, gyro bias error (deg/h)"},
      {"fig2-2", "Figure 2-2. Gyro scale-factor error against data time", Sensor::kGyro, 2, false, "beta2, gyro scale-factor error (dimensionless)"},
      {"fig2-3", "Figure 2-3. Accelerometer scale-factor error against data time", Sensor::kAccelerometer, 3, false,
       "beta3, accelerometer scale-factor error (dimensionless)"},
      {"fig2-4", "Figure 2-4. Accelerometer bias error against data time", Sensor::kAccelerometer, 4, false, "beta4, accelerometer bias error (g)"},
      {"fig2-5", "Figure 2-5. Accelerometer scale-factor error with bubble-level compensation", Sensor::kAccelerometer, 3, true,
       "beta3, accelerometer scale-factor error (dimensionless)"},
      {"fig2-6", "Figure 2-6. Accelerometer bias error with bubble-level compensation", Sensor::kAccelerometer, 4, true,
       "beta4, accelerometer bias error (g)"},
  };
  auto term = [](const CoefficientErrors& e, int t) {
    return t == 1 ? e.beta1_deg_h : t == 2 ? e.beta2 : t == 3 ? e.beta3 : e.beta4_g;
  };
  std::vector<Chart> out;
  for (const auto& f : figures) {
    Chart ch;
    ch.name = f.name;
    ch.title = f.title;
    ch.xlabel = f.xlabel;
    ch.ylabel = "data time per position, dt (min)";
    ch.x_from_zero = ch.y_from_zero = true;
    ch.caption = "Quantization is the worst case of Charts 2-1/2-2 for the spec's pulse weights; noise the one-sigma of " +
                 noise_label + " (exact kernel).";
    Series q{"readout quantization (worst case)", {}, minutes};
    const CaltimeCurve base = caltime_curve(c, s, f.sensor, SensorAxis::kHorizontal, BubbleModel::kNone, KernelChoice::kExact, dt);
    for (const auto& e : base.quantization) q.x.push_back(term(e, f.term));
    ch.series.push_back(q);
    if (!f.bubble) {
      for (const SensorAxis axis : {SensorAxis::kVertical, SensorAxis::kHorizontal}) {
        const CaltimeCurve curve = caltime_curve(c, s, f.sensor, axis, BubbleModel::kNone, KernelChoice::kExact, dt);
        Series n{std::string("noise, ") + axis_name(axis) + " input axis (one-sigma)", {}, minutes};
        for (const auto& e : curve.noise) n.x.push_back(term(e, f.term));
        ch.series.push_back(n);
      }
    } else {
      for (const BubbleModel b : {BubbleModel::kNone, BubbleModel::kModel1, BubbleModel::kModel2}) {
        const CaltimeCurve curve = caltime_curve(c, s, f.sensor, SensorAxis::kHorizontal, b, KernelChoice::kExact, dt);
        Series n{std::string("noise, horizontal, bubble ") + bubble_name(b), {}, minutes};
        for (const auto& e : curve.noise) n.x.push_back(term(e, f.term));
        ch.series.push_back(n);
      }
    }
    // The noise and quantization terms lie decades apart (Figures 2-3..2-6): a log axis shows both.
    use_log_x_where_it_spans_decades(ch, 5.0);
    out.push_back(ch);
  }
  return out;
}

std::vector<double> alignment_times_s() {
  std::vector<double> t;
  for (double m : logspace(1.0, 120.0, 36)) t.push_back(m * unit::kMinute);
  return t;
}

std::vector<Chart> alignment_time_charts(const BudgetRequest& request, const std::vector<BudgetResult>& budget,
                                         const std::vector<PublishedRecord>& published, const std::string& noise_label) {
  const std::vector<double> T = alignment_times_s();
  std::vector<double> minutes;
  for (double t : T) minutes.push_back(t / unit::kMinute);
  std::vector<Chart> out;
  for (const BudgetResult& r : budget) {
    if (r.method == Method::kMirror) continue;
    Chart ch;
    const std::string method = method_name(r.method);
    ch.name = "alignment-time-" + r.orientation.name + "-" + method;
    ch.title = "Alignment error against alignment time: " + method + ", orientation " + case_label(r.orientation.name);
    ch.xlabel = "alignment time T (min)";
    ch.ylabel = "total rotation angle (arcsec)";
    ch.logx = ch.logy = true;
    ch.caption = "The budget's parts at each data time T (isu budget --dt T): quantization, the worst case of Chart 3-6; noise, the "
                 "one-sigma of " + noise_label + " averaged over T; calibration, the one-sigma of the spec; combined, the root sum of "
                 "squares of the calibration, the quantization as a one-sigma (each readout error uniform within its bound: bound/sqrt 3) "
                 "and the noise, as isu budget's combined one-sigma.";
    if (published.empty()) ch.caption += " The source's Section 3.3 points are not drawn: they belong to its own instrument and latitude.";
    Series q{"readout quantization (worst case)", minutes, {}}, n{"instrument and laboratory noise (one-sigma)", minutes, {}},
        cal{"calibration (one-sigma)", minutes, {}}, combined{"combined (one-sigma, root sum of squares)", minutes, {}};
    for (const double t : T) {
      BudgetRequest req = request;
      req.dt_s = t;
      const BudgetResult rq = run_budget_case(req, r.orientation, r.method);
      const double qv = rq.quantization ? rq.quantization->total / unit::kArcsec : 0.0;
      q.y.push_back(qv);
      n.y.push_back(rq.noise ? rq.noise->total / unit::kArcsec : 0.0);
      cal.y.push_back(r.one_sigma.total / unit::kArcsec);
      combined.y.push_back(rq.combined ? rq.combined->total / unit::kArcsec : r.one_sigma.total / unit::kArcsec);
    }
    ch.series = {q, n, cal, combined};
    // Section 3.3's printed quantization formulas (arcsec x min) for case 1.
    for (const auto& p : published) {
      const PublishedQuantity& qj = p.quantity;
      if (qj.kind != "quantization_alignment" || qj.orientation != r.orientation.name || qj.method != method) continue;
      Series s{"Section 3.3 printed: " + format_number(p.printed) + " arcsec min / T (" + qj.measure + ")", {}, {}, true};
      for (const double m : {2.0, 5.0, 10.0, 20.0, 50.0}) {
        s.x.push_back(m);
        s.y.push_back(p.printed / m);
      }
      ch.series.push_back(s);
    }
    out.push_back(ch);
  }
  return out;
}

std::vector<Chart> contributor_charts(const std::vector<BudgetResult>& budget, std::size_t top) {
  std::vector<Chart> out;
  for (const BudgetResult& r : budget) {
    const std::string method = method_name(r.method);
    Chart ch;
    ch.name = "contributors-" + r.orientation.name + "-" + method;
    ch.title = "One-sigma variance of the total rotation by coefficient: " + method + ", orientation " + case_label(r.orientation.name);
    ch.xlabel = "coefficient";
    ch.ylabel = "share of the variance (%)";
    for (std::size_t i = 0; i < std::min(top, r.one_sigma.contributors.size()); ++i) {
      ch.bar_labels.emplace_back(r.one_sigma.contributors[i].name);
      ch.bar_values.push_back(100.0 * r.one_sigma.contributors[i].total);
    }
    if (ch.bar_labels.empty()) {
      ch.bar_labels.push_back("(no contributor)");
      ch.bar_values.push_back(0.0);
    }
    out.push_back(ch);
  }
  return out;
}

}  // namespace isu
