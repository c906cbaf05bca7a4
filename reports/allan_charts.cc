// The Allan deviation charts of a log (isu report --log, isu allan --plot): each kind's channels on
// log-log axes, gyros in deg/h and accelerometers in ug (counts as counts), each channel in one colour:
// its 68.3 % interval as a band, its deviation as points, its fitted IEEE Std 952 curve as a line;
// the slope guides -1/2 (random walk), 0 (bias instability) and +1/2 (rate random walk) through the
// first channel's resolved terms, and the values read off them: N at tau = 1 s, B at the flat
// minimum over 0.664, K at tau = 3 s.
#include <cmath>
#include <cstdio>

#include "imu_log/allan_analysis.h"
#include "models/units.h"
#include "reports/report_charts.h"

namespace isu {
namespace {

// The display unit of a kind and its factor from the channel's unit.
std::pair<std::string, double> display_unit(const std::string& unit, bool gyro) {
  if (unit == "rad/s" && gyro) return {"deg/h", 1.0 / unit::kDegPerHour};
  if (unit == "m/s^2" && !gyro) return {"ug", 1.0 / (1e-6 * unit::kStandardGravity)};
  return {unit, 1.0};
}

std::string fmt(double v) { return format_number(v, 3); }

}  // namespace

std::vector<Chart> allan_charts(const AllanAnalysis& a) {
  std::vector<Chart> out;
  for (const bool gyro : {true, false}) {
    Chart ch;
    ch.name = gyro ? "allan-gyro" : "allan-accelerometer";
    ch.title = std::string("Allan deviation of the ") + (gyro ? "gyros" : "accelerometers") + " from the log";
    ch.logx = ch.logy = true;
    ch.xlabel = "averaging time tau (s)";
    std::string unit = "", terms_text, fit_quality;
    double factor = 1.0;
    int color = 0;
    bool guided = false;
    double tau_lo = 0.0, tau_hi = 0.0;
    for (const auto& c : a.channels) {
      if (c.gyro != gyro || c.points.empty()) continue;
      std::tie(unit, factor) = display_unit(c.unit, gyro);
      ++color;
      tau_lo = c.points.front().tau_s, tau_hi = c.points.back().tau_s;
      char q[64];
      std::snprintf(q, sizeof q, "%s%s %.3g", fit_quality.empty() ? "" : ", ", c.name.c_str(), c.fit.dof > 0 ? c.fit.chi2 / c.fit.dof : 0.0);
      fit_quality += q;
      Series band{c.name + " 68.3 % interval", {}, {}, false, color};
      Series dev{c.name + " (data)", {}, {}, true, color};
      Series fit{c.name + " (fitted IEEE terms)", {}, {}, false, color};
      for (const auto& p : c.points) {
        band.x.push_back(p.tau_s), band.low.push_back(p.low * factor), band.high.push_back(p.high * factor);
        dev.x.push_back(p.tau_s), dev.y.push_back(p.deviation * factor);
        fit.x.push_back(p.tau_s), fit.y.push_back(std::sqrt(c.fit.fitted_variance(p.tau_s)) * factor);
      }
      ch.series.push_back(band);
      ch.series.push_back(dev);
      ch.series.push_back(fit);
      // The fitted terms, for the caption: the datasheet's read-offs.
      const AllanTerm &N = c.fit.terms[1], &B = c.fit.terms[2], &K = c.fit.terms[3];
      terms_text += std::string(terms_text.empty() ? "" : "; ") + c.name + ": N " +
                    (N.resolved ? fmt(N.value * factor) + " " + unit + " sqrt(s)" : "not resolved") + ", B " +
                    (B.resolved ? fmt(B.value * factor) + " " + unit : "not resolved") + ", K " +
                    (K.resolved ? fmt(K.value * factor) + " " + unit + "/sqrt(s)" : "not resolved");
      if (guided) continue;
      guided = true;
      // Slope guides through this channel's resolved terms, over the chart's tau range.
      const double t0 = c.points.front().tau_s, t1 = c.points.back().tau_s * 1.6;
      auto guide = [&](const char* title, auto f) {
        Series g{title, {}, {}, false, 0, true};
        for (int i = 0; i <= 40; ++i) {
          const double t = t0 * std::pow(t1 / t0, i / 40.0);
          g.x.push_back(t), g.y.push_back(f(t));
        }
        ch.series.push_back(g);
      };
      if (N.resolved) {
        guide("slope -1/2: random walk N / sqrt(tau)", [&](double t) { return N.value * factor / std::sqrt(t); });
        if (t0 <= 1.0 && 1.0 <= t1) ch.labels.push_back({1.0, N.value * factor, "N (" + c.name + ") at 1 s"});
      }
      if (B.resolved) {
        const double flat = std::sqrt(2.0 * std::log(2.0) / unit::kPi) * B.value * factor;  // 0.664 B
        guide("slope 0: bias instability 0.664 B", [&](double) { return flat; });
        // Where the fitted curve is lowest: B is read there.
        double best_t = t0, best = INFINITY;
        for (const auto& p : c.points) {
          const double v = std::sqrt(c.fit.fitted_variance(p.tau_s));
          if (v < best) best = v, best_t = p.tau_s;
        }
        ch.labels.push_back({best_t, flat, "B (" + c.name + ") = flat / 0.664", best_t > std::sqrt(t0 * t1)});
      }
      if (K.resolved) {
        guide("slope +1/2: rate random walk K sqrt(tau / 3)", [&](double t) { return K.value * factor * std::sqrt(t / 3.0); });
        if (t0 <= 3.0 && 3.0 <= t1) ch.labels.push_back({3.0, K.value * factor, "K (" + c.name + ") at 3 s"});
      }
    }
    if (ch.series.empty()) continue;
    ch.x_min = tau_lo, ch.x_max = tau_hi;
    ch.ylabel = "Allan deviation (" + unit + ")";
    ch.caption = "Overlapping Allan deviation of " + a.source + " (" + std::to_string(int(std::lround(a.duration_s))) + " s at " +
                 format_number(a.tau0_s, 4) + " s), octave-spaced tau, its 68.3 % interval (Greenhall's edf for the noise type identified "
                 "at each tau), and the weighted fit of quantization, random walk, bias instability, rate random walk and rate ramp "
                 "(docs/lab-data.md). Fitted terms: " + terms_text + ". The fit's chi-square per degree of freedom: " + fit_quality +
                 " (far above 1: the log is not still there, or the terms do not describe it).";
    out.push_back(ch);
  }
  return out;
}

}  // namespace isu
