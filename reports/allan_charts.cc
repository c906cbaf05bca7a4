// The Allan deviation charts of a log (isu report --log): each kind's channels on log-log axes, the
// deviation with its fitted IEEE Std 952 curve.
#include <cmath>
#include <cstdio>

#include "imu_log/allan_analysis.h"
#include "reports/report_charts.h"

namespace isu {

std::vector<Chart> allan_charts(const AllanAnalysis& a) {
  std::vector<Chart> out;
  for (const bool gyro : {true, false}) {
    Chart ch;
    ch.name = gyro ? "allan-gyro" : "allan-accelerometer";
    ch.title = std::string("Allan deviation of the ") + (gyro ? "gyros" : "accelerometers") + " from the log";
    ch.logx = ch.logy = true;
    ch.xlabel = "averaging time tau (s)";
    std::string unit, fit_quality;
    for (const auto& c : a.channels) {
      if (c.gyro != gyro) continue;
      unit = c.unit;
      char q[64];
      std::snprintf(q, sizeof q, "%s%s %.3g", fit_quality.empty() ? "" : ", ", c.name.c_str(), c.fit.dof > 0 ? c.fit.chi2 / c.fit.dof : 0.0);
      fit_quality += q;
      Series dev{c.name + " (data)", {}, {}, true};
      Series fit{c.name + " (fitted IEEE terms)", {}, {}, false};
      for (const auto& p : c.points) {
        dev.x.push_back(p.tau_s);
        dev.y.push_back(p.deviation);
        fit.x.push_back(p.tau_s);
        fit.y.push_back(std::sqrt(c.fit.fitted_variance(p.tau_s)));
      }
      ch.series.push_back(dev);
      ch.series.push_back(fit);
    }
    if (ch.series.empty()) continue;
    ch.ylabel = "Allan deviation (" + unit + ")";
    ch.caption = "Overlapping Allan deviation of " + a.source + " (" + std::to_string(int(std::lround(a.duration_s))) +
                 " s at " + std::to_string(a.tau0_s) + " s), octave-spaced tau, and the weighted fit of quantization, random walk, "
                 "bias instability, rate random walk and rate ramp (docs/lab-data.md). The fit's chi-square per degree of freedom: " +
                 fit_quality + " (far above 1: the log is not still there, or the terms do not describe it).";
    out.push_back(ch);
  }
  return out;
}

}  // namespace isu
