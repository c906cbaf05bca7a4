// The rounding of a relaxed plan design to whole positions (plan_design_parts.h): starts from the
// relaxation, greedy additions until the targets are met, then local descents.
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include <Eigen/Eigenvalues>

#include "calibration/plan_design_parts.h"

namespace isu::design {

std::vector<double> round_design(const RoundingProblem& problem) {
  const DesignOptions& o = problem.options;
  const std::vector<DesignPoint>& pts = problem.pts;
  const DesignMatrix& dm = problem.dm;
  const PointOuterProducts& outer = problem.outer;
  const auto& column_scale = problem.column_scale;
  const std::vector<DesignTarget>& targets = problem.targets;
  const TargetColumns& tc = problem.tc;
  const bool fixed_time = problem.fixed_time;
  const double T = problem.T;
  const std::vector<double>& best_w = problem.best_w;
  const std::size_t D = pts.size();
  // Rounding: whole repetitions n_d of each design point. A start gives each candidate the
  // relaxation uses its time, scaled by `factor`, in whole positions at the dwell nearest to it
  // (information grows faster than the time, so fractions of a long dwell become one shorter
  // dwell). From each start: greedy additions until the targets are met, then a local descent.
  // The starts: factor 1, and the smallest factor (x1.25 steps) whose start meets the targets
  // by itself; the shorter result is kept.
  std::map<int, double> time_of;  // candidate -> relaxed table time
  for (std::size_t d = 0; d < D; ++d) time_of[pts[d].candidate] += T * best_w[d];
  std::map<int, std::size_t> shortest;  // candidate -> its shortest design point
  for (std::size_t d = 0; d < D; ++d) {
    auto it = shortest.find(pts[d].candidate);
    if (it == shortest.end() || pts[d].cost_s < pts[it->second].cost_s) shortest[pts[d].candidate] = d;
  }
  auto start = [&](double factor) {
    std::vector<double> n(D, 0.0);
    for (const auto& [c, t0] : time_of) {
      if (t0 < 1e-3 * T) continue;
      const double t = factor * t0;
      std::size_t pick = D;
      for (std::size_t d = 0; d < D; ++d)
        if (pts[d].candidate == c && (pick == D || std::abs(pts[d].cost_s - t) < std::abs(pts[pick].cost_s - t))) pick = d;
      n[pick] += std::max(1.0, std::round(t / pts[pick].cost_s));
    }
    return n;
  };
  // The equivalent start: a count readout's information grows as the data time squared, so the
  // relaxation's n_d repetitions of dwell t_d carry what one dwell of t = sqrt(Σ n_d t_d²) does.
  // Each candidate gets one position (or repeats of the longest dwell) of `factor` times that.
  std::map<int, double> dwell2_of;  // candidate -> Σ n_d t_d²
  for (std::size_t d = 0; d < D; ++d)
    dwell2_of[pts[d].candidate] += T * best_w[d] / pts[d].cost_s * pts[d].position.data_time_s * pts[d].position.data_time_s;
  double dwell2_top = 0.0;
  for (const auto& [c, v] : dwell2_of) dwell2_top = std::max(dwell2_top, v);
  auto equivalent_start = [&](double factor) {
    std::vector<double> n(D, 0.0);
    for (const auto& [c, v] : dwell2_of) {
      if (v < 1e-6 * dwell2_top) continue;
      const double t = factor * std::sqrt(v);
      std::size_t pick = D;
      for (std::size_t d = 0; d < D; ++d)
        if (pts[d].candidate == c &&
            (pick == D || std::abs(std::log(pts[d].position.data_time_s / t)) < std::abs(std::log(pts[pick].position.data_time_s / t))))
          pick = d;
      const double t_pick = pts[pick].position.data_time_s;
      n[pick] += std::max(1.0, std::round(t * t / (t_pick * t_pick)));
    }
    return n;
  };
  auto cost = [&](const std::vector<double>& c) {
    double s = 0.0;
    for (std::size_t d = 0; d < D; ++d) s += c[d] * pts[d].cost_s;
    return s;
  };
  // A plan must also be well conditioned (DesignOptions::min_conditioning).
  auto met = [&](const Evaluation& e) {
    return e.ok && e.well_conditioned() && *std::max_element(e.h.begin(), e.h.end()) <= 1.0;
  };
  // A plan of at most DesignOptions::max_positions positions.
  auto positions = [&](const std::vector<double>& c) { return std::accumulate(c.begin(), c.end(), 0.0); };
  const double max_positions = double(o.max_positions);
  auto violation = [&](const std::vector<double>& c) -> double {  // targets: 1 or below when met
    if (positions(c) > max_positions) return INFINITY;
    const Evaluation e = evaluate(information_counts(outer, c), targets, tc, o.min_conditioning);
    return met(e) ? *std::max_element(e.h.begin(), e.h.end()) : INFINITY;
  };
  auto max_ratio = [&](const std::vector<double>& c) {  // the worst target's ratio, whatever the conditioning
    const Evaluation e = evaluate(information_counts(outer, c), targets, tc);
    return e.ok ? *std::max_element(e.h.begin(), e.h.end()) : INFINITY;
  };
  auto objective = [&](const std::vector<double>& c) {  // a fixed time: the weighted sum of variances
    const Evaluation e = evaluate(information_counts(outer, c), targets, tc);
    return e.ok ? std::accumulate(e.h.begin(), e.h.end(), 0.0) : INFINITY;
  };
  // Best-improvement descent over whole plans: remove a repetition, shorten one to the same
  // candidate's next dwell, or remove one while lengthening another used one; the move that saves
  // the most time and keeps the targets met, until none does.
  auto next_dwell = [&](std::size_t d, bool longer) {
    std::size_t pick = D;
    for (std::size_t e = 0; e < D; ++e) {
      if (pts[e].candidate != pts[d].candidate || e == d) continue;
      const bool side = longer ? pts[e].cost_s > pts[d].cost_s : pts[e].cost_s < pts[d].cost_s;
      if (side && (pick == D || std::abs(pts[e].cost_s - pts[d].cost_s) < std::abs(pts[pick].cost_s - pts[d].cost_s))) pick = e;
    }
    return pick;
  };
  auto swap_descent = [&](std::vector<double> n) {
    for (int round = 0; round < 200; ++round) {
      std::vector<std::size_t> used;
      for (std::size_t d = 0; d < D; ++d)
        if (n[d] > 0) used.push_back(d);
      double best_saving = 0.0;
      std::vector<double> best_plan;
      auto consider = [&](const std::vector<double>& m) {
        const double saving = cost(n) - cost(m);
        if (saving > best_saving + 1e-9 && violation(m) <= 1.0) best_saving = saving, best_plan = m;
      };
      for (const std::size_t d : used) {
        std::vector<double> m = n;
        m[d] -= 1.0;
        consider(m);
        if (const std::size_t s = next_dwell(d, false); s != D) {
          m[s] += 1.0;
          consider(m);
          m[s] -= 1.0;
        }
        for (const std::size_t e : used) {
          if (e == d) continue;
          const std::size_t l = next_dwell(e, true);
          if (l == D || pts[l].cost_s - pts[e].cost_s >= pts[d].cost_s) continue;
          std::vector<double> q = m;
          q[e] -= 1.0, q[l] += 1.0;
          consider(q);
        }
      }
      if (best_plan.empty()) break;
      n = best_plan;
    }
    return n;
  };
  // A fixed time: Fedorov's exchange. Each position of the plan is tried against the points the
  // gradient ranks highest and every candidate's shortest dwell; the exchange that lowers the
  // objective most (within the time) is made, until none does.
  auto exchange = [&](std::vector<double> n) {
    for (int round = 0; round < 60; ++round) {
      const Evaluation e = evaluate(information_counts(outer, n), targets, tc);
      if (!e.ok) break;
      const double now = std::accumulate(e.h.begin(), e.h.end(), 0.0);
      const std::vector<double> g = descent(dm, e, std::vector<double>(targets.size(), 1.0), targets, tc, false);
      std::vector<std::size_t> order(D);
      std::iota(order.begin(), order.end(), 0);
      const std::size_t top = std::min<std::size_t>(24, D);
      std::partial_sort(order.begin(), order.begin() + long(top), order.end(),
                        [&](std::size_t a, std::size_t b) { return g[a] / pts[a].cost_s > g[b] / pts[b].cost_s; });
      std::vector<std::size_t> tried(order.begin(), order.begin() + long(top));
      for (const auto& [c, d] : shortest) tried.push_back(d);
      double best = now * (1.0 - 1e-9);
      std::vector<double> best_plan;
      for (std::size_t d = 0; d < D; ++d) {
        if (n[d] == 0) continue;
        std::vector<double> m = n;
        m[d] -= 1.0;
        for (const std::size_t a : tried) {
          if (a == d || cost(m) + pts[a].cost_s > T * (1.0 + 1e-9)) continue;
          m[a] += 1.0;
          const double v = objective(m);
          if (v < best) best = v, best_plan = m;
          m[a] -= 1.0;
        }
      }
      if (best_plan.empty()) break;
      n = best_plan;
    }
    return n;
  };
  auto round_from = [&](std::vector<double> n) {
  if (fixed_time)
    while (cost(n) > T * (1.0 + 1e-9)) {  // the start may overrun the time: drop the longest
      std::size_t d = D;
      for (std::size_t e = 0; e < D; ++e)
        if (n[e] > 0 && (d == D || pts[e].cost_s > pts[d].cost_s)) d = e;
      n[d] -= 1.0;
    }
  // More positions than allowed (a start of many short dwells): the removal of a repetition, or
  // its merging into the next longer dwell of a used point, that leaves the targets best met
  // (for a fixed time: the weighted sum lowest), until within the limit.
  while (positions(n) > max_positions) {
    std::vector<double> best_plan;
    double best = INFINITY;
    for (std::size_t d = 0; d < D; ++d) {
      if (n[d] == 0) continue;
      std::vector<double> m = n;
      m[d] -= 1.0;
      auto consider = [&](const std::vector<double>& q) {
        const double v = fixed_time ? objective(q) : max_ratio(q);
        if (best_plan.empty() || v < best) best = v, best_plan = q;
      };
      consider(m);
      // Merged into a used point of the same candidate (each move is a full evaluation: only
      // these, not every pair of points, so that the loop stays linear in the plan's size).
      for (std::size_t e = 0; e < D; ++e) {
        if (m[e] == 0 || pts[e].candidate != pts[d].candidate) continue;
        const std::size_t l = next_dwell(e, true);
        if (l == D) continue;
        std::vector<double> q = m;
        q[e] -= 1.0, q[l] += 1.0;
        if (!fixed_time || cost(q) <= T * (1.0 + 1e-9)) consider(q);
      }
    }
    n = best_plan;
  }
  const std::vector<double> ones(targets.size(), 1.0);
  // Greedy additions: the repetition that helps most per second (the gradient of the p-weighted
  // ratios), until the targets are met (or, for a fixed time, until nothing more fits).
  for (int guard = 0; guard < 100000; ++guard) {
    const Evaluation e = evaluate(information_counts(outer, n), targets, tc, o.min_conditioning, true);
    if (!fixed_time && met(e)) break;
    std::size_t pick = D;
    double best = -1.0;
    auto fits = [&](std::size_t d) {
      return positions(n) + 1.0 <= max_positions && (!fixed_time || cost(n) + pts[d].cost_s <= T * (1.0 + 1e-9));
    };
    if (!e.ok) {
      // Still singular: the point with the most information per second on the directions the
      // plan does not yet observe (each block's near-null space, in the design-wide column scale).
      const auto M = information_counts(outer, n);
      std::array<Eigen::MatrixXd, 6> null;
      for (int b = 0; b < 6; ++b) {
        const Eigen::MatrixXd A = column_scale[std::size_t(b)].asDiagonal() * M[std::size_t(b)] * column_scale[std::size_t(b)].asDiagonal();
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A);
        const double top = std::max(es.eigenvalues().maxCoeff(), 1e-300);
        int k = 0;
        while (k < A.rows() && es.eigenvalues()[k] <= 1e-10 * top) ++k;
        null[std::size_t(b)] = column_scale[std::size_t(b)].asDiagonal() * es.eigenvectors().leftCols(k);
      }
      // Among the candidates' shortest dwells: observing costs least there (a longer dwell adds
      // information as t² but observes nothing new).
      for (const auto& [c, d] : shortest) {
        if (!fits(d)) continue;
        double gain = 0.0;
        for (int b = 0; b < 6; ++b)
          if (null[std::size_t(b)].cols() > 0) gain += (dm.R[std::size_t(b)].row(Eigen::Index(d)) * null[std::size_t(b)]).squaredNorm();
        if (gain / pts[d].cost_s > best) best = gain / pts[d].cost_s, pick = d;
      }
    } else if (!e.well_conditioned()) {
      // Poorly conditioned: the point with the most information per second along the weakest
      // directions of the blocks below the margin.
      for (std::size_t d = 0; d < D; ++d) {
        if (!fits(d)) continue;
        double gain = 0.0;
        for (int b = 0; b < 6; ++b)
          if (!e.conditioned[std::size_t(b)]) gain += std::pow(dm.R[std::size_t(b)].row(Eigen::Index(d)).dot(e.weakest[std::size_t(b)]), 2);
        if (gain / pts[d].cost_s > best) best = gain / pts[d].cost_s, pick = d;
      }
    } else {
      const std::vector<double> lambda = fixed_time ? ones : p_weights(e.h, 256.0);
      const std::vector<double> g = descent(dm, e, lambda, targets, tc, false);
      if (fixed_time) {
        // The objective's actual fall per second: its gradient overstates what a long dwell adds
        // (the variances fall as 1/information, not linearly), and a fixed time spent on a few
        // long dwells leaves the rest poorly known. The twelve best by the gradient are tried.
        const double now = std::accumulate(e.h.begin(), e.h.end(), 0.0);
        std::vector<std::size_t> order(D);
        std::iota(order.begin(), order.end(), 0);
        std::partial_sort(order.begin(), order.begin() + std::min<std::size_t>(12, D), order.end(),
                          [&](std::size_t a, std::size_t b) { return g[a] / pts[a].cost_s > g[b] / pts[b].cost_s; });
        std::vector<std::size_t> tried(order.begin(), order.begin() + std::min<std::size_t>(12, D));
        for (const auto& [c, d] : shortest) tried.push_back(d);  // and every candidate's shortest dwell
        for (const std::size_t d : tried) {
          if (!fits(d)) continue;
          std::vector<double> m = n;
          m[d] += 1.0;
          const double gain = (now - objective(m)) / pts[d].cost_s;
          if (gain > best) best = gain, pick = d;
        }
      } else {
        for (std::size_t d = 0; d < D; ++d)
          if (fits(d) && g[d] / pts[d].cost_s > best) best = g[d] / pts[d].cost_s, pick = d;
      }
    }
    if (pick == D && positions(n) + 1.0 > max_positions) {
      // At the position limit: a used position lengthened to its candidate's next dwell, the one
      // that helps most per second it adds.
      const double now = fixed_time ? objective(n) : max_ratio(n);
      std::size_t from = D, to = D;
      double best_gain = 0.0;
      for (std::size_t d = 0; d < D; ++d) {
        if (n[d] == 0) continue;
        const std::size_t l = next_dwell(d, true);
        if (l == D) continue;
        std::vector<double> m = n;
        m[d] -= 1.0, m[l] += 1.0;
        if (fixed_time && cost(m) > T * (1.0 + 1e-9)) continue;
        const double gain = (now - (fixed_time ? objective(m) : max_ratio(m))) / (pts[l].cost_s - pts[d].cost_s);
        if (gain > best_gain) best_gain = gain, from = d, to = l;
      }
      if (from == D) break;
      n[from] -= 1.0, n[to] += 1.0;
      continue;
    }
    if (pick == D) break;
    n[pick] += 1.0;
  }
  // Local descent: remove a repetition, or move it to the same candidate's next shorter dwell,
  // while the targets stay met (a fixed time: while the objective falls, for moves to a longer
  // dwell that still fits); longest first, until nothing changes.
  std::vector<std::size_t> order(D);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return pts[a].cost_s > pts[b].cost_s; });
  for (int pass = 0; pass < 50; ++pass) {
    bool changed = false;
    for (const std::size_t d : order) {
      while (n[d] > 0) {
        if (fixed_time) {
          const std::size_t up = next_dwell(d, true);
          if (up == D) break;
          std::vector<double> m = n;
          m[d] -= 1.0, m[up] += 1.0;
          if (cost(m) <= T * (1.0 + 1e-9) && objective(m) < objective(n) * (1.0 - 1e-12)) n = m, changed = true;
          else break;
          continue;
        }
        std::vector<double> m = n;
        m[d] -= 1.0;
        if (violation(m) <= 1.0) {
          n = m, changed = true;
          continue;
        }
        const std::size_t down = next_dwell(d, false);
        if (down == D) break;
        m[down] += 1.0;
        if (violation(m) <= 1.0) n = m, changed = true;
        else break;
      }
    }
    if (!changed) break;
  }
  if (!fixed_time) n = swap_descent(n);
  else n = exchange(n);
  return n;
  };
  // Of two whole plans for targets: one that meets them within the limits beats one that does
  // not; then the shorter, or (neither meeting them) the one closer to meeting them.
  auto better = [&](const std::vector<double>& a, const std::vector<double>& b) {
    const double va = violation(a), vb = violation(b);
    if ((va <= 1.0) != (vb <= 1.0)) return va <= 1.0;
    if (va <= 1.0) return cost(a) < cost(b);
    return max_ratio(a) < max_ratio(b);
  };
  // A fixed time starts from nothing: observability first, at the shortest dwells, then the time
  // filled where it helps most.
  std::vector<double> n = round_from(fixed_time ? std::vector<double>(D, 0.0) : start(1.0));
  if (!fixed_time) {
    // More starts: the smallest scaling of the relaxation that meets the targets by itself, and
    // every candidate once at its shortest dwell (a rich plan the descent then thins).
    for (double factor = 1.25; factor < 1e3; factor *= 1.25) {
      const std::vector<double> s0 = start(factor);
      if (violation(s0) > 1.0) continue;
      const std::vector<double> m = round_from(s0);
      if (better(m, n)) n = m;
      break;
    }
    std::vector<double> rich(D, 0.0);
    for (const auto& [c, d] : shortest) rich[d] = 1.0;
    const std::vector<double> m = round_from(rich);
    if (better(m, n)) n = m;
    for (double factor = 1.0; factor < 1e3; factor *= 1.25) {
      const std::vector<double> s0 = equivalent_start(factor);
      if (violation(s0) > 1.0) continue;
      const std::vector<double> q = round_from(s0);
      if (better(q, n)) n = q;
      break;
    }
    if (violation(n) > 1.0) {
      // Nothing met within the limits yet: the candidates the relaxation uses most, each once at
      // its longest dwell, as many as the position limit allows (where the limit binds, long
      // dwells carry the most information per position).
      std::vector<std::pair<double, int>> by_time;
      for (const auto& [c, t0] : time_of) by_time.push_back({-t0, c});
      std::sort(by_time.begin(), by_time.end());
      std::vector<double> s0(D, 0.0);
      for (std::size_t i = 0; i < by_time.size() && double(i) < max_positions; ++i) {
        std::size_t pick = D;
        for (std::size_t d = 0; d < D; ++d)
          if (pts[d].candidate == by_time[i].second && (pick == D || pts[d].cost_s > pts[pick].cost_s)) pick = d;
        s0[pick] += 1.0;
      }
      const std::vector<double> q = round_from(s0);
      if (better(q, n)) n = q;
    }
  } else {
    // The largest equivalent start within the time (bisection on its factor), then filled.
    double lo = 0.0, hi = 1.0;
    while (cost(equivalent_start(hi)) <= T && hi < 1e3) lo = hi, hi *= 2.0;
    for (int i = 0; i < 30; ++i) {
      const double mid = 0.5 * (lo + hi);
      (cost(equivalent_start(mid)) <= T ? lo : hi) = mid;
    }
    if (lo > 0.0) {
      const std::vector<double> q = round_from(equivalent_start(lo));
      if (cost(q) <= T * (1.0 + 1e-9) && objective(q) < objective(n)) n = q;
    }
  }
  return n;
}

}  // namespace isu::design
