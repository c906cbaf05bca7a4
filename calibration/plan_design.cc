// design_plan() (plan_design.h): the options' checks, the candidates, and the design from its
// parts (plan_design_parts.h): points, relaxation, rounding, the plan written out.
#include "calibration/plan_design.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <nlohmann/json.hpp>

#include "calibration/plan_design_parts.h"
#include "calibration/plan_information.h"
#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/random_stream.h"
#include "models/test_table.h"
#include "models/units.h"

namespace isu {
// The parts of the design (plan_design_parts.h).
using namespace design;

namespace {

std::string names_of(const std::vector<int>& idx) {
  std::string s;
  for (const int i : idx) s += (s.empty() ? "" : ", ") + coefficient_name(i);
  return s;
}

}  // namespace

bool TableLimits::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (axes != 1 && axes != 2 && axes != 4) return fail("table.axes: " + std::to_string(axes) + "; allowed: 1, 2 or 4");
  if (!(max_rate_rad_s > 0.0 && max_rate_rad_s <= 2 * kPi * 10))
    return fail("table.max_rate: " + format_si(max_rate_rad_s, dim::kAngularRate) + "; allowed: above 0, up to 3600 deg/s");
  if (!(move_s >= 0.0 && move_s <= 86400.0)) return fail("table.move_time: " + format_number(move_s) + " s; allowed: 0 to 1 day");
  if (!(settle_s >= 0.0 && settle_s <= 86400.0)) return fail("table.settle_time: " + format_number(settle_s) + " s; allowed: 0 to 1 day");
  if (!(max_dwell_s >= 1.0 && max_dwell_s <= 86400.0))
    return fail("table.max_dwell: " + format_number(max_dwell_s) + " s; allowed: 1 s to 1 day");
  return true;
}

TableLimits parse_table_limits(const nlohmann::json& j, const std::string& label) {
  const JsonObject root(j, label);
  const JsonObject o = root.has("table") ? root.child("table") : root;
  if (root.has("table")) root.allow_only({"table", "comment", "schema"});
  o.allow_only({"axes", "max_rate", "move_time", "settle_time", "max_dwell", "comment"});
  TableLimits t;
  if (o.has("axes")) {
    const double a = o.get_number("axes");
    if (a != 1 && a != 2 && a != 4) throw InputError(o.path("axes"), format_number(a) + " is not allowed; allowed: 1 (rotary only), 2 or 4");
    t.axes = int(a);
  }
  if (o.has("max_rate")) t.max_rate_rad_s = o.get_positive_quantity("max_rate", dim::kAngularRate, "12 deg/s");
  if (o.has("move_time")) t.move_s = o.get_non_negative_quantity("move_time", dim::kTime, "30 s");
  if (o.has("settle_time")) t.settle_s = o.get_non_negative_quantity("settle_time", dim::kTime, "30 s");
  if (o.has("max_dwell")) t.max_dwell_s = o.get_positive_quantity("max_dwell", dim::kTime, "20 min");
  std::string why;
  if (!t.IsValid(&why)) throw InputError(label, why);
  return t;
}

bool DesignOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!table.IsValid(why)) return false;
  if (!spec.IsValid(why)) return false;
  // Readings without any error would carry unbounded information: every plan meets every target.
  for (const auto kind : {InstrumentKind::kGyro, InstrumentKind::kAccelerometer}) {
    const bool pulses = kind == InstrumentKind::kGyro ? spec.gyro_pulse_output : spec.accel_pulse_output;
    const bool noisy = noise && (spec.has_instrument_noise(kind) || !(kind == InstrumentKind::kGyro ? noise->gyro_noise : noise->accelerometer_noise).empty() ||
                                 !noise->angular_displacement.empty() || !noise->environment_acceleration.empty());
    if (!noisy && !(quantization && pulses))
      return fail(std::string("DesignOptions.noise: none for the ") + kind_name(kind) + "s" +
                  (pulses ? " with quantization off" : ", whose spec has no pulse output to quantize") +
                  ": their readings would have no error and any plan would meet any target; allowed: the spec's noise terms "
                  "(--noise spec), source or a spectra file");
  }
  if (!(clock_hz > 0.0)) return fail("DesignOptions.clock_hz: " + format_number(clock_hz) + "; allowed: above 0");
  if (targets.empty() && !total_time_s) return fail("DesignOptions.targets: none, and no total time; allowed: at least one target, or a total time");
  if (total_time_s && !(*total_time_s > 0.0 && *total_time_s <= max_total_time_s))
    return fail("DesignOptions.total_time_s: " + format_number(total_time_s.value_or(0.0)) + " s; allowed: above 0, up to " +
                format_number(max_total_time_s) + " s");
  // A limit checked first (issue 31): each target is a column of every evaluation, and the
  // quantities a plan can be designed for number a few hundred (60 coefficients, 48 budget measures).
  if (targets.size() > kMaxDesignTargets)
    return fail("DesignOptions.targets: " + std::to_string(targets.size()) + " targets; allowed: at most " +
                std::to_string(kMaxDesignTargets) + " (each coefficient once: gyro.bias=... names three)");
  for (const auto& t : targets)
    if (!(t.sigma > 0.0) || t.W.rows() != kCoefficientCount) return fail("DesignOptions.targets: " + t.name + " has no valid one-sigma");
  // One target per quantity: "gyro.bias=0.01deg/h" with "gyro2.bias=0.02deg/h" would leave the
  // design to meet one of them unseen (the same value twice is the same target, and kept).
  for (std::size_t a = 0; a < targets.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      if (targets[a].name == targets[b].name && targets[a].sigma != targets[b].sigma)
        return fail((targets[a].field.empty() ? std::string("DesignOptions.targets") : targets[a].field) + ": " + targets[a].name +
                    " targeted twice, \"" + targets[b].text + "\" and \"" + targets[a].text + "\"; allowed: one target one-sigma per coefficient");
  if (candidates.dwell_s.empty()) return fail("DesignOptions.candidates.dwell_s: empty; allowed: one or more data times");
  for (const double d : candidates.dwell_s)
    if (!(d >= 1.0 && d <= table.max_dwell_s))
      return fail("DesignOptions.candidates.dwell_s: " + format_number(d) + " s; allowed: 1 s up to table.max_dwell (" +
                  format_number(table.max_dwell_s) + " s)");
  for (const int n : candidates.turns)
    if (n < 1 || n > 1000) return fail("DesignOptions.candidates.turns: " + std::to_string(n) + "; allowed: 1 to 1000");
  if (candidates.random < 0 || candidates.random > 10000)
    return fail("DesignOptions.candidates.random: " + std::to_string(candidates.random) + "; allowed: 0 to 10000");
  if (!(min_conditioning >= 0.0 && min_conditioning < 0.5))
    return fail("DesignOptions.min_conditioning: " + format_number(min_conditioning) + "; allowed: 0 up to 0.5");
  if (!(max_total_time_s > 0.0 && max_total_time_s <= 365.0 * 86400.0))
    return fail("DesignOptions.max_total_time_s: " + format_number(max_total_time_s) + " s; allowed: above 0, up to a year");
  if (max_positions < kMinDesignPositions || max_positions > 100000)
    return fail("DesignOptions.max_positions: " + std::to_string(max_positions) + "; allowed: " + std::to_string(kMinDesignPositions) +
                " (one reading of each gyro per position for its " + std::to_string(kGyroTermCount) + " terms) to 100000");
  if (max_iterations < 10 || max_iterations > 1000000)
    return fail("DesignOptions.max_iterations: " + std::to_string(max_iterations) + "; allowed: 10 to 1000000");
  return true;
}

double plan_table_time_s(const CalibrationPlan& plan, const TableLimits& table) {
  double t = 0.0;
  for (const auto& p : plan.positions) t += p.data_time_s + table.move_s + table.settle_s;
  return t;
}

std::vector<PlanPosition> candidate_positions(const DesignOptions& o) {
  std::vector<PlanPosition> out;
  const CandidateOptions& c = o.candidates;
  // A rotary-only table keeps the instrument as mounted (body 3 up) and sets only its heading.
  const std::vector<Vec3> ups = o.table.axes == 1 ? std::vector<Vec3>{Vec3::UnitZ()} : up_directions(c);
  const std::vector<double> headings = o.table.axes == 1 ? std::vector<double>{0.0, 90.0, 180.0, 270.0} : std::vector<double>{0.0, 90.0};
  for (const Vec3& up : ups)
    for (const double h : headings) out.push_back(static_position(up, h));
  if (o.table.axes != 1) {
    RandomStream rng(c.seed, 7);
    for (int i = 0; i < c.random; ++i) {
      Vec3 u(rng.normal(), rng.normal(), rng.normal());
      if (u.norm() < 1e-6) u = Vec3::UnitZ();
      PlanPosition p = static_position(u, 360.0 * rng.uniform());
      p.name = "random " + std::to_string(i + 1) + ": " + p.name;
      out.push_back(p);
    }
  }
  if (c.rotations) {
    // About every direction up that the static candidates use (the axes, and the diagonals: a turn
    // about a diagonal couples two axes' rates, which the misalignments and cross terms need).
    const std::vector<Vec3> axes = o.table.axes == 1 ? std::vector<Vec3>{Vec3::UnitZ()} : up_directions(c);
    for (const Vec3& a : axes) {
      PlanPosition p = static_position(a, 0.0);
      p.rate_rad_s = o.table.max_rate_rad_s;
      p.name = "turning about up " + vector_text(a);
      out.push_back(p);
    }
  }
  for (const auto& g : c.given) out.push_back(g);
  return out;
}

DesignResult design_plan(const DesignOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError("", why);
  CalibrationPlan frame;
  frame.name = "designed plan";
  frame.earth = o.earth;
  frame.clock_hz = o.clock_hz;
  const CaltimeSpectra* noise = o.noise ? &*o.noise : nullptr;

  const std::vector<PlanPosition> candidates = candidate_positions(o);
  const std::vector<DesignPoint> pts = design_points(o, frame, candidates);
  const std::size_t D = pts.size();
  if (D == 0) throw InputError("DesignOptions.candidates", "none; allowed: axes, diagonals, rotations, random or a given list");
  const DesignMatrix dm = design_matrix(pts);
  const PointOuterProducts outer = outer_products(dm);
  // The design-wide scale of each coefficient: the inverse norm of its column over every point.
  std::array<Eigen::VectorXd, 6> column_scale;
  for (int b = 0; b < 6; ++b)
    column_scale[std::size_t(b)] = dm.R[std::size_t(b)].colwise().norm().transpose().cwiseMax(1e-300).cwiseInverse();

  // Observability from the candidate set: every design point at once.
  {
    const auto M = information(dm, std::vector<double>(D, 1.0 / double(D)), true);
    Eigen::MatrixXd full = Eigen::MatrixXd::Zero(kCoefficientCount, kCoefficientCount);
    for (int b = 0; b < 6; ++b) full.block(blocks()[std::size_t(b)].first, blocks()[std::size_t(b)].first, M[std::size_t(b)].rows(), M[std::size_t(b)].cols()) = M[std::size_t(b)];
    const std::vector<int> bad = unobserved_coefficients(full, std::vector<bool>(kCoefficientCount, true));
    if (!bad.empty())
      throw GeometryError("the candidate set does not observe " + names_of(bad) +
                          "; allowed: candidates that observe every coefficient (add diagonals, rotations or random directions)");
  }

  // The goal: targets (minimise the time that meets them all), or a fixed total time (A-optimal
  // on the targets as weights, else on the spec's one-sigmas).
  // The same target given twice (the same quantity and one-sigma: IsValid refuses different ones)
  // is one target.
  std::vector<DesignTarget> targets;
  for (const auto& t : o.targets) {
    bool seen = false;
    for (const auto& u : targets) seen = seen || (u.name == t.name && u.sigma == t.sigma);
    if (!seen) targets.push_back(t);
  }
  const bool fixed_time = o.total_time_s.has_value();
  // With prior_targets, every coefficient no target names gets the spec's one-sigma as a target.
  // For a fixed time with no targets the same one-sigmas weight the A-optimal sum.
  const std::size_t explicit_targets = targets.size();
  if (o.prior_targets || (fixed_time && targets.empty()))
    for (int i = 0; i < kCoefficientCount; ++i) {
      const double prior = o.spec.one_sigma[i] / coefficient_info(i).display_unit_si;
      bool named = false;
      for (std::size_t k = 0; k < explicit_targets; ++k)
        named = named || (targets[k].W.cols() == 1 && targets[k].W(i, 0) == 1.0 && targets[k].W.col(0).norm() == 1.0);
      if (named) continue;
      if (prior > 0.0) targets.push_back(coefficient_target(i, prior));
      else if (fixed_time && explicit_targets == 0) targets.push_back(coefficient_target(i, 1.0));
    }

  const TargetColumns tc = target_columns(targets);

  const Relaxation relaxation = relax(dm, targets, tc, fixed_time, o.max_iterations);
  const double best_time = relaxation.best_time, lower = relaxation.lower_bound;
  const std::vector<double>& best_w = relaxation.w;
  const int iterations = relaxation.iterations;
  // For targets the bound above is on the weighted sum; the plain maximum's minimum is at least it.
  DesignResult res;
  res.candidates = int(candidates.size());
  res.design_points = int(D);
  res.iterations = iterations;

  // A target the limits cannot reach: named, with the one-sigma it reaches within them (its
  // floor, `floor_how` says how it was found) and the time it would need (the bound: no plan from
  // these candidates needs less). `sigma_ratio`: the floor over the target, per target.
  auto unreachable = [&](const std::vector<double>& sigma_ratio, const std::string& floor_how) {
    std::size_t worst = 0;
    for (std::size_t k = 0; k < sigma_ratio.size(); ++k)
      if (sigma_ratio[k] > sigma_ratio[worst]) worst = k;
    const auto& t = targets[worst];
    const double floor = t.sigma * sigma_ratio[worst];
    const std::string field = t.text.empty() ? "the prior one-sigma of " + t.name + " (--prior-targets)" : t.field + " " + t.text;
    const auto h_text = [](double s) { return format_number(s / 3600.0, 3) + " h"; };
    return InputError(field, "unreachable within " + h_text(o.max_total_time_s) + " of table time and " + std::to_string(o.max_positions) +
                                 " positions (--max-time, --max-positions): the one-sigma of " + t.name + " reaches " +
                                 format_number(floor / t.unit_si, 3) + " " + t.unit + " there (" + floor_how + "), and " +
                                 format_number(t.sigma / t.unit_si) + " " + t.unit + " needs at least " + h_text(std::max(lower, 0.0)) +
                                 " of table time from these candidates and data times; allowed: a target at or above the floor, a longer "
                                 "--max-time, more --max-positions, or longer data times");
  };
  if (!fixed_time) {
    res.relaxed_time_s = best_time;
    res.lower_bound_s = std::min(lower, best_time);
    // Refused on the bound, not the best design found: an unconverged relaxation's best lies above
    // the optimum and would refuse a target that a plan can still meet.
    if (lower > o.max_total_time_s) {
      std::vector<double> ratio = evaluate(information(dm, best_w, true), targets, tc).h;  // each target's time
      for (auto& v : ratio) v = std::sqrt(v / o.max_total_time_s);
      throw unreachable(ratio, "the relaxation's best design in that time");
    }
  }
  const double T = fixed_time ? *o.total_time_s : best_time;
  if (fixed_time) res.relaxed_time_s = res.lower_bound_s = T;  // the time is given; the report says what it buys

  std::vector<double> n = round_design({o, pts, dm, outer, column_scale, targets, tc, fixed_time, T, best_w});
  auto cost = [&](const std::vector<double>& c) {
    double s = 0.0;
    for (std::size_t d = 0; d < D; ++d) s += c[d] * pts[d].cost_s;
    return s;
  };
  auto meets = [&](const std::vector<double>& c) {
    const Evaluation e = evaluate(information_counts(outer, c), targets, tc, o.min_conditioning);
    return e.ok && e.well_conditioned() && *std::max_element(e.h.begin(), e.h.end()) <= 1.0 + 1e-9 &&
           cost(c) <= o.max_total_time_s * (1.0 + 1e-9);
  };
  if (!fixed_time && !meets(n)) {
    // The position limit binds (the rounding keeps it, and then misses a target): a Lagrangian
    // price on each position, as table time it costs beyond its own, steers the relaxation and
    // the rounding to fewer and longer dwells. Doubled from one move and settle until a plan
    // within the limits meets the targets; the bound above stays the one without the price.
    for (double price = std::max(60.0, o.table.move_s + o.table.settle_s); price <= 64.0 * 3600.0; price *= 2.0) {
      std::vector<DesignPoint> priced = pts;
      for (auto& p : priced) p.cost_s += price;
      DesignMatrix dm_priced = dm;
      dm_priced.cost_s.array() += price;
      const Relaxation r = relax(dm_priced, targets, tc, false, o.max_iterations);
      std::vector<double> m = round_design({o, priced, dm_priced, outer, column_scale, targets, tc, false, r.best_time, r.w});
      if (meets(m)) {
        n = m;  // the lowest price that meets them: higher ones only lengthen the dwells further
        break;
      }
    }
  }
  const Evaluation final_eval = evaluate(information_counts(outer, n), targets, tc);
  res.conditioning = final_eval.ok ? worst_conditioning(information_counts(outer, n)) : 0.0;
  if (!final_eval.ok) throw GeometryError("the rounded plan does not observe every coefficient; allowed: a longer total time");
  if (!fixed_time && (cost(n) > o.max_total_time_s * (1.0 + 1e-9) ||
                      *std::max_element(final_eval.h.begin(), final_eval.h.end()) > 1.0 + 1e-9)) {
    // No whole plan within the limits meets every target: what the best one found reaches.
    std::vector<double> ratio = final_eval.h;
    for (auto& v : ratio) v = std::sqrt(v);
    double used = 0.0;
    for (const double c : n) used += c;
    throw unreachable(ratio, "the best plan found within the limits: " + format_number(used) + " positions, " +
                                 format_number(cost(n) / 3600.0, 3) + " h");
  }

  // The plan, positions in candidate order, then by dwell (calibration_plan_to_json writes it as
  // simulate-calibration and calibrate read it back: exactly this plan).
  res.plan = frame;
  res.plan.name = "designed plan";
  std::map<std::string, int> used;
  for (std::size_t d = 0; d < D; ++d)
    for (int r = 0; r < int(n[d]); ++r) {
      PlanPosition p = pts[d].position;
      const std::string base = p.name + (p.turns ? ", " + std::to_string(p.turns) + " turns" : ", " + format_number(p.data_time_s) + " s");
      const int k = ++used[base];
      p.name = base + (k > 1 ? " #" + std::to_string(k) : "");
      res.plan.positions.push_back(p);
    }
  res.total_time_s = cost(n);
  res.plan.comment = "Designed by isu design-plan: " + std::to_string(res.plan.positions.size()) + " positions, " +
                     format_number(res.total_time_s / 3600.0, 4) + " h of table time with moves and settling (" +
                     format_number(o.table.move_s + o.table.settle_s) + " s a position).";

  const Eigen::MatrixXd C = predicted_covariance(res.plan, o.spec, noise, o.quantization);
  res.predicted_sigma = C.diagonal().cwiseMax(0.0).cwiseSqrt();
  for (const auto& t : o.targets) {
    const double var = (t.W.transpose() * C * t.W).trace();
    res.targets.push_back({t.name, t.unit, t.sigma / t.unit_si, std::sqrt(std::max(var, 0.0)) / t.unit_si});
  }
  return res;
}

}  // namespace isu
