// Figures 5-3..5-13 from the simulation presets, with the Table 5 entries overlaid.
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "models/units.h"
#include "reports/report_charts.h"
#include "simulate/simulation.h"

namespace isu {
namespace {

struct PresetRun {
  SimConfig config;
  SimOutput output;
};

PresetRun run_preset(const std::string& name, int trials, const std::string& dir) {
  PresetRun p{load_sim_config(preset_path(name, dir)), {}};
  p.config.trials = trials;
  p.output = run_simulation(p.config, 0, trials, 0);
  return p;
}

double rms_arcsec(const SimResult& r) {
  double s = 0.0;
  for (const double e : r.per_trial_rad) s += e * e;
  return std::sqrt(s / double(std::max<std::size_t>(1, r.per_trial_rad.size()))) / unit::kArcsec;
}

double total_minutes(const SimResult& r) { return r.window.K * r.window.dt_s / unit::kMinute; }

// rms against K dt for the results passing `keep`, sorted by K dt.
Series against_time(const PresetRun& p, const std::string& title, const std::function<bool(const SimResult&)>& keep) {
  std::vector<std::pair<double, double>> pts;
  for (const auto& r : p.output.results)
    if (keep(r)) pts.emplace_back(total_minutes(r), rms_arcsec(r));
  std::sort(pts.begin(), pts.end());
  Series s{title, {}, {}};
  for (const auto& [x, y] : pts) {
    s.x.push_back(x);
    s.y.push_back(y);
  }
  return s;
}

// The printed Table 5-1 entries of one estimator (and orientation), at their K dt.
Series printed_points(const std::vector<VerifyOutcome>& outcomes, const std::string& estimator, const std::string& orientation,
                      int K_only) {
  Series s{"Table 5-1 printed (" + estimator + (orientation.empty() ? "" : ", " + orientation) + ")", {}, {}, true};
  for (const auto& o : outcomes) {
    const auto& q = o.record.quantity.simulation;
    if (!q || q->preset != "table5-1") continue;
    if (q->estimator.value_or("") != estimator) continue;
    if (!orientation.empty() && q->orientation.value_or("") != orientation) continue;
    if (K_only > 0 && q->K.value_or(0.0) != K_only) continue;
    s.x.push_back(q->K.value_or(1.0) * q->dt_s.value_or(0.0) / unit::kMinute);
    s.y.push_back(o.record.printed);
  }
  return s;
}

Chart rms_chart(const std::string& name, const std::string& title, const std::string& xlabel, const std::string& per) {
  Chart ch;
  ch.name = name;
  ch.title = title;
  ch.xlabel = xlabel;
  ch.ylabel = "rms rotational alignment error (arcsec)" + per;
  return ch;
}

}  // namespace

std::vector<Chart> simulation_charts(int trials, const std::string& dir, const std::vector<VerifyOutcome>& outcomes) {
  std::vector<Chart> out;
  if (trials <= 0) return out;
  const std::string per = " (" + std::to_string(trials) + " trials)";

  const PresetRun f3 = run_preset("fig5-3", trials, dir);
  for (const char* o : {"case1", "case2"}) {
    Chart ch = rms_chart(std::string("fig5-3-") + o, std::string("Figure 5-3. Posterior-mean estimate of the instantaneous components, level, ") + o,
                         "alignment time K dt (min)", per);
    ch.x_from_zero = ch.y_from_zero = true;
    for (const int K : {1, 2, 5, 10})
      ch.series.push_back(against_time(f3, "C, K = " + std::to_string(K), [&](const SimResult& r) { return r.orientation == o && r.window.K == K; }));
    ch.series.push_back(printed_points(outcomes, "C", o, 0));
    out.push_back(ch);
  }

  const PresetRun f4 = run_preset("fig5-4", trials, dir);
  {
    Chart ch = rms_chart("fig5-4", "Figure 5-4. Simple average (K = 1), level alignment", "alignment time dt (min)", per);
    for (const char* o : {"case1", "case2"})
      ch.series.push_back(against_time(f4, std::string("A, ") + o, [&](const SimResult& r) { return r.orientation == o; }));
    for (const char* o : {"case1", "case2"}) ch.series.push_back(printed_points(outcomes, "A", o, 1));
    out.push_back(ch);
  }

  const std::pair<const char*, const char*> iterative[] = {
      {"fig5-5", "0.25"}, {"fig5-6", "0.5"}, {"fig5-7", "1"}, {"fig5-8", "2"},
      {"fig5-9", "0.25"}, {"fig5-10", "0.5"}, {"fig5-11", "1"}, {"fig5-12", "2"}};
  for (const auto& [name, dt] : iterative) {
    const PresetRun p = run_preset(name, trials, dir);
    Chart ch;
    ch.name = name;
    ch.title = p.config.description.empty() ? name : p.config.description;
    ch.xlabel = "time from the level start (min)";
    ch.ylabel = "rotational alignment error (arcsec)";
    std::map<Estimator, Series> rms, first;
    for (const auto& r : p.output.results) {
      auto& s = rms[r.estimator];
      s.title = estimator_code(r.estimator) + " rms" + per;
      s.x.push_back(r.t_end_s / unit::kMinute);
      s.y.push_back(rms_arcsec(r));
      if (r.estimator == Estimator::kCIterative) {
        auto& f = first[r.estimator];
        f.title = "C-iterative, trial 1 (the source plots single trials)";
        f.x.push_back(r.t_end_s / unit::kMinute);
        f.y.push_back(r.per_trial_rad.empty() ? 0.0 : r.per_trial_rad[0] / unit::kArcsec);
      }
    }
    for (auto& [e, s] : rms) ch.series.push_back(s);
    for (auto& [e, s] : first) ch.series.push_back(s);
    // The phase of the LF motion (the source's dashed sine): the tilt itself.
    Series lf{"LF tilt about its axis (arcsec)", {}, {}};
    const double t_last = p.output.results.empty() ? 0.0 : p.output.results.back().t_end_s;
    const Vec3 axis = p.config.lab.motion.harmonics.empty() ? Vec3::UnitY() : p.config.lab.motion.harmonics[0].axis_earth;
    for (int i = 0; i <= 200; ++i) {
      const double t = t_last * i / 200.0;
      lf.x.push_back(t / unit::kMinute);
      lf.y.push_back(p.config.lab.motion.rotation_vector(t).dot(axis) / unit::kArcsec);
    }
    ch.series.push_back(lf);
    ch.caption = std::string("K = 5, dt = ") + dt + " min; each point is the estimate from the last K dt of data.";
    out.push_back(ch);
  }

  const PresetRun f13 = run_preset("fig5-13", trials, dir);
  {
    Chart ch = rms_chart("fig5-13", "Figure 5-13. Gyrocompass alignment, simple average, and with the instantaneous gravity estimate (case I)",
                         "alignment time K dt (min)", per);
    for (const Estimator e : {Estimator::kD, Estimator::kCD})
      for (const int K : {1, 5})
        ch.series.push_back(against_time(f13, estimator_code(e) + ", K = " + std::to_string(K),
                                         [&](const SimResult& r) { return r.estimator == e && r.window.K == K; }));
    ch.series.push_back(printed_points(outcomes, "D", "case1", 0));
    out.push_back(ch);
  }

  // Ours against every printed Table 5 entry.
  Chart cmp;
  cmp.name = "table5-comparison";
  cmp.title = "Tables 5-1..5-4: our rms (2000 trials) against the printed 10-trial rms";
  cmp.xlabel = "printed (arcsec)";
  cmp.ylabel = "isu (arcsec)";
  cmp.logx = cmp.logy = true;
  Series rep{"reproduces (within the 10-trial range)", {}, {}, true}, known{"known discrepancy (see its reason)", {}, {}, true};
  double lo = 1e300, hi = 0;
  for (const auto& o : outcomes) {
    if (!o.record.quantity.simulation) continue;
    Series& s = o.within ? rep : known;
    s.x.push_back(o.record.printed);
    s.y.push_back(o.ours);
    lo = std::min({lo, o.record.printed, std::max(o.ours, 1e-3)});
    hi = std::max({hi, o.record.printed, o.ours});
  }
  if (hi > 0) {
    cmp.series = {rep, known, Series{"equal", {lo, hi}, {lo, hi}}};
    out.push_back(cmp);
  }
  return out;
}

}  // namespace isu
