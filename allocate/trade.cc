// The trade (allocate/trade.h): every combination of the catalogue judged by the allocation, the plan
// design, the budget's time to target and the costs; the cheapest, and the front of cost against
// the binding target's floor.
#include "allocate/trade.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include "calibration/calibration_data.h"
#include "models/data_time.h"
#include "models/input_error.h"
#include "models/units.h"

namespace isu {
namespace {

constexpr int kGyroCoefficients = kInstrumentsPerKind * kGyroTermCount;

bool is_gyro_coefficient(int i) { return i < kGyroCoefficients; }

std::string minutes_text(double s) { return format_number(s / unit::kMinute, 4) + " min"; }

// What would have to change for a target the hardware alone exceeds: a one-sigma target of the
// budget may be met by a longer alignment (the time to target with a perfect calibration); otherwise
// the laboratory or the instruments.
std::string what_would_change(const BudgetRequest& req, const AllocationTarget& t) {
  const std::string hardware = "a quieter laboratory, instruments with less noise or finer quantization";
  if (t.navigation || t.worst_case) return hardware;
  BudgetRequest perfect = req;
  perfect.spec.one_sigma.setZero();
  perfect.spec.correlations.clear();
  perfect.dt_s.reset();
  NoiseVarianceCache cache(perfect);
  const BudgetResult r = run_budget_case(perfect, t.orientation, t.method);
  const TargetAnswer a = time_to_target(perfect, r, t.measure, t.target_rad, cache);
  if (a.dt_s) return "an alignment of at least " + minutes_text(*a.dt_s) + " (with a perfect calibration), or " + hardware;
  return hardware + " (no alignment time meets it: the floor is " + format_number(a.floor_rad / unit::kArcsec, 4) + " arcsec at " +
         minutes_text(a.floor_dt_s) + ")";
}

}  // namespace

InstrumentSpec combined_spec(const InstrumentSpec& gyros, const InstrumentSpec& accelerometers, const CatalogueLaboratory& laboratory) {
  InstrumentSpec s = gyros;
  s.name = gyros.name + " + " + accelerometers.name;
  s.mounting.accel = accelerometers.mounting.accel;
  s.accel_pulses_per_s_per_mps2 = accelerometers.accel_pulses_per_s_per_mps2;
  s.accel_quantization_pulses = accelerometers.accel_quantization_pulses;
  s.accel_pulse_output = accelerometers.accel_pulse_output;
  for (int k = 3; k < 6; ++k) s.noise[std::size_t(k)] = accelerometers.noise[std::size_t(k)];
  for (int i = kGyroCoefficients; i < kCoefficientCount; ++i) {
    s.nominal[i] = accelerometers.nominal[i];
    s.one_sigma[i] = accelerometers.one_sigma[i];
    s.bound[i] = accelerometers.bound[i];
    s.bound_given[std::size_t(i)] = accelerometers.bound_given[std::size_t(i)];
    s.held[std::size_t(i)] = accelerometers.held[std::size_t(i)];
  }
  // Each kind's correlations from its own spec; none across the two.
  s.correlations.clear();
  for (const Correlation& c : gyros.correlations)
    if (is_gyro_coefficient(c.a) && is_gyro_coefficient(c.b)) s.correlations.push_back(c);
  for (const Correlation& c : accelerometers.correlations)
    if (!is_gyro_coefficient(c.a) && !is_gyro_coefficient(c.b)) s.correlations.push_back(c);
  if (laboratory.autocollimator_azimuth_rad) {
    s.autocollimator_azimuth_sigma_rad = *laboratory.autocollimator_azimuth_rad;
    s.autocollimator_azimuth_bound_given = false;
  }
  if (laboratory.autocollimator_zenith_rad) {
    s.autocollimator_zenith_sigma_rad = *laboratory.autocollimator_zenith_rad;
    s.autocollimator_zenith_bound_given = false;
  }
  return s;
}

bool TradeOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& f, const std::string& what) {
    if (why) *why = "TradeOptions." + f + ": " + what;
    return false;
  };
  const Catalogue& c = catalogue;
  if (c.gyros.empty()) return fail("catalogue.gyros", "none; allowed: one or more candidates");
  if (c.accelerometers.empty()) return fail("catalogue.accelerometers", "none; allowed: one or more candidates");
  if (c.laboratories.empty()) return fail("catalogue.laboratories", "none; allowed: one or more candidates");
  auto cost_ok = [](double x) { return std::isfinite(x) && x >= 0.0; };
  for (const auto* list : {&c.gyros, &c.accelerometers})
    for (const auto& x : *list)
      if (!cost_ok(x.cost)) return fail("catalogue." + x.name + ".cost", format_number(x.cost) + "; allowed: 0 or more");
  for (const auto& x : c.laboratories)
    if (!cost_ok(x.cost)) return fail("catalogue." + x.name + ".cost", format_number(x.cost) + "; allowed: 0 or more");
  if (!cost_ok(c.calibration_cost_per_hour)) return fail("catalogue.calibration_cost_per_hour", format_number(c.calibration_cost_per_hour) + "; allowed: 0 or more");
  if (!cost_ok(c.alignment_cost_per_hour)) return fail("catalogue.alignment_cost_per_hour", format_number(c.alignment_cost_per_hour) + "; allowed: 0 or more");
  if (c.alignment_times_s.empty()) return fail("catalogue.alignment_times_s", "none; allowed: one or more data times");
  for (double t : c.alignment_times_s)
    if (!(t >= kMinDataTimeS && t <= kMaxDataTimeS)) return fail("catalogue.alignment_times_s", format_number(t) + " s; allowed: 0.06 s to 1e6 min");
  if (threads < 0 || threads > 256) return fail("threads", std::to_string(threads) + "; allowed: 0 (the machine's cores) to 256");
  AllocateOptions a;
  a.budget = budget;
  a.targets = targets;
  a.weights = weights;
  a.at_least = at_least;
  std::string inner;
  if (!a.IsValid(&inner)) return fail("allocation", inner);
  return true;
}

TradeRow trade_combination(const TradeOptions& options, std::size_t gyro, std::size_t accelerometer, std::size_t laboratory, double data_time_s) {
  const Catalogue& cat = options.catalogue;
  const CatalogueLaboratory& lab = cat.laboratories.at(laboratory);
  TradeRow row;
  row.gyro = gyro;
  row.accelerometer = accelerometer;
  row.laboratory = laboratory;
  row.data_time_s = data_time_s;
  row.hardware_cost = cat.gyros.at(gyro).cost + cat.accelerometers.at(accelerometer).cost + lab.cost;

  // 1. The allocation: the hardware's noise, quantization and autocollimator as they are, no one-sigma
  //    above the instrument's own.
  AllocateOptions a;
  a.budget = options.budget;
  a.budget.spec = combined_spec(cat.gyros[gyro].spec, cat.accelerometers[accelerometer].spec, lab);
  a.budget.spectra = lab.laboratory.spectra;
  a.budget.laboratory = laboratory_description(lab.laboratory.name);
  a.budget.dt_s = data_time_s;
  a.targets = options.targets;
  a.weights = options.weights;
  a.at_least = options.at_least;
  a.at_most_baseline = true;
  a.held = {"quantization", "noise", "autocollimator", "laboratory"};
  AllocationResult alloc;
  try {
    alloc = allocate(a);
  } catch (const AllocationFloorError& e) {
    const AllocationTarget& t = options.targets[e.target_index()];
    row.failed_target = t.text;
    row.floor = e.floor();
    const std::string floor_text = t.navigation ? format_number(e.floor(), 4) + " m" : format_number(e.floor() / unit::kArcsec, 4) + " arcsec";
    row.reason = "the hardware alone (noise, quantization, laboratory" + std::string(t.navigation ? ", navigation noise" : "") + ") gives " +
                 floor_text + " over " + minutes_text(data_time_s) + " of alignment (" + t.orientation.name + ", " + method_name(t.method) +
                 "); would need " + what_would_change(a.budget, t);
    row.total_cost = row.hardware_cost;
    return row;
  } catch (const GeometryError& e) {
    row.reason = std::string("the allocation failed: ") + e.what();
    row.total_cost = row.hardware_cost;
    return row;
  }
  double best_multiplier = -1.0;
  for (const AllocatedTarget& t : alloc.targets)
    if (t.multiplier > best_multiplier) {
      best_multiplier = t.multiplier;
      row.binding_target = t.target.text;
      row.binding_floor_ratio = t.fixed_rad / t.target.target_rad;
    }

  // 2. The plan against the one-sigmas below the instrument's own.
  InstrumentSpec calibrated = alloc.spec;
  DesignOptions d;
  d.spec = a.budget.spec;
  d.earth = options.budget.earth;
  if (lab.table) d.table = *lab.table;
  d.noise = a.budget.spec.has_instrument_noise() ? spec_noise_laboratory(lab.laboratory.spectra) : lab.laboratory.spectra;
  for (int i = 0; i < kCoefficientCount; ++i) {
    const AllocatedTerm& t = alloc.terms[std::size_t(i)];
    if (t.free || t.held || !(t.allowed < t.baseline * (1.0 - 1e-9))) continue;
    DesignTarget target = coefficient_target(i, t.allowed);
    target.field = "the allocated one-sigma";
    target.text = t.name + "=" + format_number(t.allowed, 4) + " " + t.unit;
    d.targets.push_back(std::move(target));
  }
  row.calibrated_terms = int(d.targets.size());
  if (!d.targets.empty()) {
    try {
      const DesignResult plan = design_plan(d);
      row.calibration_time_s = plan.total_time_s;
      row.positions = int(plan.plan.positions.size());
      row.plan = plan.plan;
      for (int i = 0; i < kCoefficientCount; ++i) {
        const TermInfo& info = coefficient_info(i);
        calibrated.one_sigma[i] = std::min(calibrated.one_sigma[i], plan.predicted_sigma[i] * info.display_unit_si);
      }
    } catch (const InputError& e) {
      row.failed_target.clear();
      row.reason = std::string("the calibration cannot reach the allocated one-sigmas: ") + e.what();
      row.total_cost = row.hardware_cost;
      return row;
    }
  }
  row.spec = calibrated;

  // 3. The alignment time: the budget's time to target with the plan's one-sigmas.
  BudgetRequest req = a.budget;
  req.spec = calibrated;
  req.dt_s.reset();
  NoiseVarianceCache cache(req);
  row.alignment_time_s = 0.0;
  bool timed = false;
  for (const AllocationTarget& t : options.targets) {
    if (t.worst_case) continue;
    if (t.navigation) {
      row.alignment_time_s = std::max(row.alignment_time_s, data_time_s);
      timed = true;
      continue;
    }
    const BudgetResult r = run_budget_case(req, t.orientation, t.method);
    const TargetAnswer ans = time_to_target(req, r, t.measure, t.target_rad, cache);
    row.alignment_time_s = std::max(row.alignment_time_s, ans.dt_s ? std::min(*ans.dt_s, data_time_s) : data_time_s);
    timed = true;
  }
  if (!timed) row.alignment_time_s = data_time_s;

  // 4. The cost.
  row.feasible = true;
  row.calibration_cost = cat.calibration_cost_per_hour * row.calibration_time_s / 3600.0;
  row.alignment_cost = cat.alignment_cost_per_hour * row.alignment_time_s / 3600.0;
  row.total_cost = row.hardware_cost + row.calibration_cost + row.alignment_cost;
  return row;
}

TradeResult run_trade(const TradeOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("", why);
  const Catalogue& c = options.catalogue;
  TradeResult out;
  for (std::size_t l = 0; l < c.laboratories.size(); ++l)
    for (std::size_t g = 0; g < c.gyros.size(); ++g)
      for (std::size_t a = 0; a < c.accelerometers.size(); ++a)
        for (double t : c.alignment_times_s) {
          TradeRow r;
          r.gyro = g;
          r.accelerometer = a;
          r.laboratory = l;
          r.data_time_s = t;
          out.rows.push_back(r);
        }
  // The combinations are independent: a pool of threads takes them in turn. The first error (a
  // geometry the budget cannot solve) is raised once they have all stopped.
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t workers = std::min<std::size_t>(out.rows.size(), options.threads > 0 ? std::size_t(options.threads) : cores);
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(out.rows.size());
  auto work = [&]() {
    for (std::size_t i; (i = next++) < out.rows.size();) {
      try {
        const TradeRow& r = out.rows[i];
        out.rows[i] = trade_combination(options, r.gyro, r.accelerometer, r.laboratory, r.data_time_s);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);

  // The cheapest (the first in catalogue order among equals), and the front.
  std::vector<std::size_t> feasible;
  for (std::size_t i = 0; i < out.rows.size(); ++i)
    if (out.rows[i].feasible) feasible.push_back(i);
  std::stable_sort(feasible.begin(), feasible.end(), [&](std::size_t x, std::size_t y) { return out.rows[x].total_cost < out.rows[y].total_cost; });
  if (!feasible.empty()) out.best = feasible.front();
  double least_floor = INFINITY;
  for (std::size_t i : feasible)
    if (out.rows[i].binding_floor_ratio < least_floor) {
      least_floor = out.rows[i].binding_floor_ratio;
      out.pareto.push_back(i);
    }
  return out;
}

}  // namespace isu
