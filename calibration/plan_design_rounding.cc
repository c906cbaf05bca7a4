// The rounding of a relaxed plan design to whole positions (plan_design_parts.h): starts from the
// relaxation, greedy additions until the targets are met, then local descents.
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include <Eigen/Eigenvalues>

#include "calibration/plan_design_parts.h"

namespace isu::design {

namespace {

// The rounding's state and its steps: whole repetitions n_d of each design point. A start gives each
// candidate the relaxation uses its time, scaled by `factor`, in whole positions at the dwell nearest
// to it (information grows faster than the time, so fractions of a long dwell become one shorter
// dwell). From each start: trims to the limits, greedy additions until the targets are met, then
// local descents (round_from); the best of several starts is kept (run).
class Rounding {
 public:
  explicit Rounding(const RoundingProblem& p)
      : o_(p.options), pts_(p.pts), dm_(p.dm), outer_(p.outer), column_scale_(p.column_scale), targets_(p.targets), tc_(p.tc),
        fixed_time_(p.fixed_time), T_(p.T), D_(p.pts.size()), max_positions_(double(p.options.max_positions)) {
    for (std::size_t d = 0; d < D_; ++d) time_of_[pts_[d].candidate] += T_ * p.best_w[d];
    for (std::size_t d = 0; d < D_; ++d) {
      auto it = shortest_.find(pts_[d].candidate);
      if (it == shortest_.end() || pts_[d].cost_s < pts_[it->second].cost_s) shortest_[pts_[d].candidate] = d;
    }
    for (std::size_t d = 0; d < D_; ++d)
      dwell2_of_[pts_[d].candidate] += T_ * p.best_w[d] / pts_[d].cost_s * pts_[d].position.data_time_s * pts_[d].position.data_time_s;
    for (const auto& [c, v] : dwell2_of_) dwell2_top_ = std::max(dwell2_top_, v);
  }

  std::vector<double> run() const;

 private:
  // --- the starts ---
  std::vector<double> start(double factor) const {
    std::vector<double> n(D_, 0.0);
    for (const auto& [c, t0] : time_of_) {
      if (t0 < 1e-3 * T_) continue;
      const double t = factor * t0;
      std::size_t pick = D_;
      for (std::size_t d = 0; d < D_; ++d)
        if (pts_[d].candidate == c && (pick == D_ || std::abs(pts_[d].cost_s - t) < std::abs(pts_[pick].cost_s - t))) pick = d;
      n[pick] += std::max(1.0, std::round(t / pts_[pick].cost_s));
    }
    return n;
  }
  // The equivalent start: a count readout's information grows as the data time squared, so the
  // relaxation's n_d repetitions of dwell t_d carry what one dwell of t = sqrt(Σ n_d t_d²) does.
  // Each candidate gets one position (or repeats of the longest dwell) of `factor` times that.
  std::vector<double> equivalent_start(double factor) const {
    std::vector<double> n(D_, 0.0);
    for (const auto& [c, v] : dwell2_of_) {
      if (v < 1e-6 * dwell2_top_) continue;
      const double t = factor * std::sqrt(v);
      std::size_t pick = D_;
      for (std::size_t d = 0; d < D_; ++d)
        if (pts_[d].candidate == c &&
            (pick == D_ || std::abs(std::log(pts_[d].position.data_time_s / t)) < std::abs(std::log(pts_[pick].position.data_time_s / t))))
          pick = d;
      const double t_pick = pts_[pick].position.data_time_s;
      n[pick] += std::max(1.0, std::round(t * t / (t_pick * t_pick)));
    }
    return n;
  }

  // --- the measures of a whole plan ---
  // The information of plan `c`: from the last plan summed in full, when the two differ in at most
  // four points (the searches ask about plans a move or two apart), else summed in full (and kept).
  // Always relative to a full sum, so no rounding accumulates.
  std::array<Eigen::MatrixXd, 6> info(const std::vector<double>& c) const {
    if (base_plan_.size() == c.size()) {
      std::size_t changed[4];
      int k = 0;
      for (std::size_t d = 0; d < D_ && k <= 4; ++d)
        if (c[d] != base_plan_[d]) {
          if (k < 4) changed[k] = d;
          ++k;
        }
      if (k <= 4) {
        std::array<Eigen::MatrixXd, 6> M = base_info_;
        for (int i = 0; i < k; ++i) {
          const std::size_t d = changed[i];
          for (int b = 0; b < 6; ++b) {
            const Eigen::Index s = outer_.size[std::size_t(b)];
            M[std::size_t(b)] += (c[d] - base_plan_[d]) * Eigen::Map<const Eigen::MatrixXd>(outer_.flat[std::size_t(b)].row(Eigen::Index(d)).data(), s, s);
          }
        }
        return M;
      }
    }
    base_info_ = information_counts(outer_, c);
    base_plan_ = c;
    return base_info_;
  }
  double cost(const std::vector<double>& c) const {
    double s = 0.0;
    for (std::size_t d = 0; d < D_; ++d) s += c[d] * pts_[d].cost_s;
    return s;
  }
  // A plan must also be well conditioned (DesignOptions::min_conditioning).
  bool met(const Evaluation& e) const { return e.ok && e.well_conditioned() && *std::max_element(e.h.begin(), e.h.end()) <= 1.0; }
  // A plan of at most DesignOptions::max_positions positions.
  static double positions(const std::vector<double>& c) { return std::accumulate(c.begin(), c.end(), 0.0); }
  double violation(const std::vector<double>& c) const {  // targets: 1 or below when met
    if (positions(c) > max_positions_) return INFINITY;
    const Evaluation e = evaluate(info(c), targets_, tc_, o_.min_conditioning);
    return met(e) ? *std::max_element(e.h.begin(), e.h.end()) : INFINITY;
  }
  double max_ratio(const std::vector<double>& c) const {  // the worst target's ratio, whatever the conditioning
    const Evaluation e = evaluate(info(c), targets_, tc_);
    return e.ok ? *std::max_element(e.h.begin(), e.h.end()) : INFINITY;
  }
  double objective(const std::vector<double>& c) const {  // a fixed time: the weighted sum of variances
    const Evaluation e = evaluate(info(c), targets_, tc_);
    return e.ok ? std::accumulate(e.h.begin(), e.h.end(), 0.0) : INFINITY;
  }
  bool within_time(const std::vector<double>& c) const { return cost(c) <= T_ * (1.0 + 1e-9); }
  // The same candidate's next longer (or shorter) dwell than point d's; D_ when there is none.
  std::size_t next_dwell(std::size_t d, bool longer) const {
    std::size_t pick = D_;
    for (std::size_t e = 0; e < D_; ++e) {
      if (pts_[e].candidate != pts_[d].candidate || e == d) continue;
      const bool side = longer ? pts_[e].cost_s > pts_[d].cost_s : pts_[e].cost_s < pts_[d].cost_s;
      if (side && (pick == D_ || std::abs(pts_[e].cost_s - pts_[d].cost_s) < std::abs(pts_[pick].cost_s - pts_[d].cost_s))) pick = e;
    }
    return pick;
  }
  // Of two whole plans for targets: one that meets them within the limits beats one that does
  // not; then the shorter, or (neither meeting them) the one closer to meeting them.
  bool better(const std::vector<double>& a, const std::vector<double>& b) const {
    const double va = violation(a), vb = violation(b);
    if ((va <= 1.0) != (vb <= 1.0)) return va <= 1.0;
    if (va <= 1.0) return cost(a) < cost(b);
    return max_ratio(a) < max_ratio(b);
  }

  // --- the steps from one start ---
  std::vector<double> round_from(std::vector<double> n) const {
    if (fixed_time_) n = trim_to_time(n);
    n = trim_to_position_limit(n);
    n = greedy_additions(n);
    n = local_descent(n);
    return fixed_time_ ? exchange(n) : swap_descent(n);
  }
  // The start may overrun the fixed time: drop the longest.
  std::vector<double> trim_to_time(std::vector<double> n) const {
    while (cost(n) > T_ * (1.0 + 1e-9)) {
      std::size_t d = D_;
      for (std::size_t e = 0; e < D_; ++e)
        if (n[e] > 0 && (d == D_ || pts_[e].cost_s > pts_[d].cost_s)) d = e;
      n[d] -= 1.0;
    }
    return n;
  }
  // More positions than allowed (a start of many short dwells): the removal of a repetition, or its
  // merging into the next longer dwell of a used point, that leaves the targets best met (for a fixed
  // time: the weighted sum lowest), until within the limit.
  std::vector<double> trim_to_position_limit(std::vector<double> n) const {
    while (positions(n) > max_positions_) {
      std::vector<double> best_plan;
      double best = INFINITY;
      for (std::size_t d = 0; d < D_; ++d) {
        if (n[d] == 0) continue;
        std::vector<double> m = n;
        m[d] -= 1.0;
        auto consider = [&](const std::vector<double>& q) {
          const double v = fixed_time_ ? objective(q) : max_ratio(q);
          if (best_plan.empty() || v < best) best = v, best_plan = q;
        };
        consider(m);
        // Merged into a used point of the same candidate (each move is a full evaluation: only
        // these, not every pair of points, so that the loop stays linear in the plan's size).
        for (std::size_t e = 0; e < D_; ++e) {
          if (m[e] == 0 || pts_[e].candidate != pts_[d].candidate) continue;
          const std::size_t l = next_dwell(e, true);
          if (l == D_) continue;
          std::vector<double> q = m;
          q[e] -= 1.0, q[l] += 1.0;
          if (!fixed_time_ || within_time(q)) consider(q);
        }
      }
      n = best_plan;
    }
    return n;
  }
  // The point with the most information per second on the directions the plan does not yet observe
  // (each block's near-null space, in the design-wide column scale), among the candidates' shortest
  // dwells: observing costs least there (a longer dwell adds information as t² but observes nothing
  // new). D_ when none fits.
  template <typename Fits>
  std::size_t most_informative_on_the_null_space(const std::vector<double>& n, const Fits& fits) const {
    const auto M = info(n);
    std::array<Eigen::MatrixXd, 6> null;
    for (int b = 0; b < 6; ++b) {
      const Eigen::MatrixXd A = column_scale_[std::size_t(b)].asDiagonal() * M[std::size_t(b)] * column_scale_[std::size_t(b)].asDiagonal();
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A);
      const double top = std::max(es.eigenvalues().maxCoeff(), 1e-300);
      int k = 0;
      while (k < A.rows() && es.eigenvalues()[k] <= 1e-10 * top) ++k;
      null[std::size_t(b)] = column_scale_[std::size_t(b)].asDiagonal() * es.eigenvectors().leftCols(k);
    }
    std::size_t pick = D_;
    double best = -1.0;
    for (const auto& [c, d] : shortest_) {
      if (!fits(d)) continue;
      double gain = 0.0;
      for (int b = 0; b < 6; ++b)
        if (null[std::size_t(b)].cols() > 0) gain += (dm_.R[std::size_t(b)].row(Eigen::Index(d)) * null[std::size_t(b)]).squaredNorm();
      if (gain / pts_[d].cost_s > best) best = gain / pts_[d].cost_s, pick = d;
    }
    return pick;
  }
  // Poorly conditioned: the point with the most information per second along the weakest
  // directions of the blocks below the margin.
  template <typename Fits>
  std::size_t most_informative_on_the_weakest(const Evaluation& e, const Fits& fits) const {
    std::size_t pick = D_;
    double best = -1.0;
    for (std::size_t d = 0; d < D_; ++d) {
      if (!fits(d)) continue;
      double gain = 0.0;
      for (int b = 0; b < 6; ++b)
        if (!e.conditioned[std::size_t(b)]) gain += std::pow(dm_.R[std::size_t(b)].row(Eigen::Index(d)).dot(e.weakest[std::size_t(b)]), 2);
      if (gain / pts_[d].cost_s > best) best = gain / pts_[d].cost_s, pick = d;
    }
    return pick;
  }
  // Observable and well conditioned: the repetition that helps most per second. For targets, by the
  // gradient of the p-weighted ratios. For a fixed time, by the objective's actual fall per second:
  // its gradient overstates what a long dwell adds (the variances fall as 1/information, not
  // linearly), and a fixed time spent on a few long dwells leaves the rest poorly known. The twelve
  // best by the gradient are tried, and every candidate's shortest dwell.
  template <typename Fits>
  std::size_t most_helpful(const std::vector<double>& n, const Evaluation& e, const Fits& fits) const {
    const std::vector<double> lambda = fixed_time_ ? std::vector<double>(targets_.size(), 1.0) : p_weights(e.h, 256.0);
    const std::vector<double> g = descent(dm_, e, lambda, targets_, tc_, false);
    std::size_t pick = D_;
    double best = -1.0;
    if (fixed_time_) {
      const double now = std::accumulate(e.h.begin(), e.h.end(), 0.0);
      std::vector<std::size_t> order(D_);
      std::iota(order.begin(), order.end(), 0);
      std::partial_sort(order.begin(), order.begin() + std::min<std::size_t>(12, D_), order.end(),
                        [&](std::size_t a, std::size_t b) { return g[a] / pts_[a].cost_s > g[b] / pts_[b].cost_s; });
      std::vector<std::size_t> tried(order.begin(), order.begin() + std::min<std::size_t>(12, D_));
      for (const auto& [c, d] : shortest_) tried.push_back(d);
      for (const std::size_t d : tried) {
        if (!fits(d)) continue;
        std::vector<double> m = n;
        m[d] += 1.0;
        const double gain = (now - objective(m)) / pts_[d].cost_s;
        if (gain > best) best = gain, pick = d;
      }
    } else {
      for (std::size_t d = 0; d < D_; ++d)
        if (fits(d) && g[d] / pts_[d].cost_s > best) best = g[d] / pts_[d].cost_s, pick = d;
    }
    return pick;
  }
  // At the position limit: a used position lengthened to its candidate's next dwell, the one that
  // helps most per second it adds; false when none helps.
  bool lengthen_one(std::vector<double>& n) const {
    const double now = fixed_time_ ? objective(n) : max_ratio(n);
    std::size_t from = D_, to = D_;
    double best_gain = 0.0;
    for (std::size_t d = 0; d < D_; ++d) {
      if (n[d] == 0) continue;
      const std::size_t l = next_dwell(d, true);
      if (l == D_) continue;
      std::vector<double> m = n;
      m[d] -= 1.0, m[l] += 1.0;
      if (fixed_time_ && cost(m) > T_ * (1.0 + 1e-9)) continue;
      const double gain = (now - (fixed_time_ ? objective(m) : max_ratio(m))) / (pts_[l].cost_s - pts_[d].cost_s);
      if (gain > best_gain) best_gain = gain, from = d, to = l;
    }
    if (from == D_) return false;
    n[from] -= 1.0, n[to] += 1.0;
    return true;
  }
  // Greedy additions until the targets are met (or, for a fixed time, until nothing more fits):
  // observability first, then conditioning, then the targets.
  std::vector<double> greedy_additions(std::vector<double> n) const {
    for (int guard = 0; guard < 100000; ++guard) {
      const Evaluation e = evaluate(info(n), targets_, tc_, o_.min_conditioning, true);
      if (!fixed_time_ && met(e)) break;
      // The plan's positions and cost once per addition, not once per point asked about.
      const bool room = positions(n) + 1.0 <= max_positions_;
      const double spent = fixed_time_ ? cost(n) : 0.0;
      auto fits = [&](std::size_t d) { return room && (!fixed_time_ || spent + pts_[d].cost_s <= T_ * (1.0 + 1e-9)); };
      const std::size_t pick = !e.ok ? most_informative_on_the_null_space(n, fits)
                               : !e.well_conditioned() ? most_informative_on_the_weakest(e, fits)
                                                       : most_helpful(n, e, fits);
      if (pick == D_ && positions(n) + 1.0 > max_positions_) {
        if (!lengthen_one(n)) break;
        continue;
      }
      if (pick == D_) break;
      n[pick] += 1.0;
    }
    return n;
  }
  // Local descent: remove a repetition, or move it to the same candidate's next shorter dwell, while
  // the targets stay met (a fixed time: while the objective falls, for moves to a longer dwell that
  // still fits); longest first, until nothing changes.
  std::vector<double> local_descent(std::vector<double> n) const {
    std::vector<std::size_t> order(D_);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return pts_[a].cost_s > pts_[b].cost_s; });
    for (int pass = 0; pass < 50; ++pass) {
      bool changed = false;
      for (const std::size_t d : order) {
        while (n[d] > 0) {
          if (fixed_time_) {
            const std::size_t up = next_dwell(d, true);
            if (up == D_) break;
            std::vector<double> m = n;
            m[d] -= 1.0, m[up] += 1.0;
            if (within_time(m) && objective(m) < objective(n) * (1.0 - 1e-12)) n = m, changed = true;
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
          if (down == D_) break;
          m[down] += 1.0;
          if (violation(m) <= 1.0) n = m, changed = true;
          else break;
        }
      }
      if (!changed) break;
    }
    return n;
  }
  // Best-improvement descent over whole plans (targets): remove a repetition, shorten one to the same
  // candidate's next dwell, or remove one while lengthening another used one; the move that saves the
  // most time and keeps the targets met, until none does.
  std::vector<double> swap_descent(std::vector<double> n) const {
    for (int round = 0; round < 200; ++round) {
      std::vector<std::size_t> used;
      for (std::size_t d = 0; d < D_; ++d)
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
        if (const std::size_t s = next_dwell(d, false); s != D_) {
          m[s] += 1.0;
          consider(m);
          m[s] -= 1.0;
        }
        for (const std::size_t e : used) {
          if (e == d) continue;
          const std::size_t l = next_dwell(e, true);
          if (l == D_ || pts_[l].cost_s - pts_[e].cost_s >= pts_[d].cost_s) continue;
          std::vector<double> q = m;
          q[e] -= 1.0, q[l] += 1.0;
          consider(q);
        }
      }
      if (best_plan.empty()) break;
      n = best_plan;
    }
    return n;
  }
  // A fixed time: Fedorov's exchange. Each position of the plan is tried against the points the
  // gradient ranks highest and every candidate's shortest dwell; the exchange that lowers the
  // objective most (within the time) is made, until none does.
  std::vector<double> exchange(std::vector<double> n) const {
    for (int round = 0; round < 60; ++round) {
      const Evaluation e = evaluate(info(n), targets_, tc_);
      if (!e.ok) break;
      const double now = std::accumulate(e.h.begin(), e.h.end(), 0.0);
      const std::vector<double> g = descent(dm_, e, std::vector<double>(targets_.size(), 1.0), targets_, tc_, false);
      std::vector<std::size_t> order(D_);
      std::iota(order.begin(), order.end(), 0);
      const std::size_t top = std::min<std::size_t>(24, D_);
      std::partial_sort(order.begin(), order.begin() + long(top), order.end(),
                        [&](std::size_t a, std::size_t b) { return g[a] / pts_[a].cost_s > g[b] / pts_[b].cost_s; });
      std::vector<std::size_t> tried(order.begin(), order.begin() + long(top));
      for (const auto& [c, d] : shortest_) tried.push_back(d);
      double best = now * (1.0 - 1e-9);
      std::vector<double> best_plan;
      for (std::size_t d = 0; d < D_; ++d) {
        if (n[d] == 0) continue;
        std::vector<double> m = n;
        m[d] -= 1.0;
        for (const std::size_t a : tried) {
          if (a == d || cost(m) + pts_[a].cost_s > T_ * (1.0 + 1e-9)) continue;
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
  }

  const DesignOptions& o_;
  const std::vector<DesignPoint>& pts_;
  const DesignMatrix& dm_;
  const PointOuterProducts& outer_;
  const std::array<Eigen::VectorXd, 6>& column_scale_;
  const std::vector<DesignTarget>& targets_;
  const TargetColumns& tc_;
  const bool fixed_time_;
  const double T_;
  const std::size_t D_;
  const double max_positions_;
  std::map<int, double> time_of_;            // candidate -> relaxed table time
  mutable std::vector<double> base_plan_;               // info(): the last plan summed in full
  mutable std::array<Eigen::MatrixXd, 6> base_info_;  // and its information
  std::map<int, std::size_t> shortest_;      // candidate -> its shortest design point
  std::map<int, double> dwell2_of_;          // candidate -> Σ n_d t_d²
  double dwell2_top_ = 0.0;
};

std::vector<double> Rounding::run() const {
  // A fixed time starts from nothing: observability first, at the shortest dwells, then the time
  // filled where it helps most.
  std::vector<double> n = round_from(fixed_time_ ? std::vector<double>(D_, 0.0) : start(1.0));
  if (!fixed_time_) {
    // More starts: the smallest scaling of the relaxation that meets the targets by itself, and
    // every candidate once at its shortest dwell (a rich plan the descent then thins).
    for (double factor = 1.25; factor < 1e3; factor *= 1.25) {
      const std::vector<double> s0 = start(factor);
      if (violation(s0) > 1.0) continue;
      const std::vector<double> m = round_from(s0);
      if (better(m, n)) n = m;
      break;
    }
    std::vector<double> rich(D_, 0.0);
    for (const auto& [c, d] : shortest_) rich[d] = 1.0;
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
      for (const auto& [c, t0] : time_of_) by_time.push_back({-t0, c});
      std::sort(by_time.begin(), by_time.end());
      std::vector<double> s0(D_, 0.0);
      for (std::size_t i = 0; i < by_time.size() && double(i) < max_positions_; ++i) {
        std::size_t pick = D_;
        for (std::size_t d = 0; d < D_; ++d)
          if (pts_[d].candidate == by_time[i].second && (pick == D_ || pts_[d].cost_s > pts_[pick].cost_s)) pick = d;
        s0[pick] += 1.0;
      }
      const std::vector<double> q = round_from(s0);
      if (better(q, n)) n = q;
    }
  } else {
    // The largest equivalent start within the time (bisection on its factor), then filled.
    double lo = 0.0, hi = 1.0;
    while (cost(equivalent_start(hi)) <= T_ && hi < 1e3) lo = hi, hi *= 2.0;
    for (int i = 0; i < 30; ++i) {
      const double mid = 0.5 * (lo + hi);
      (cost(equivalent_start(mid)) <= T_ ? lo : hi) = mid;
    }
    if (lo > 0.0) {
      const std::vector<double> q = round_from(equivalent_start(lo));
      if (within_time(q) && objective(q) < objective(n)) n = q;
    }
  }
  return n;
}

}  // namespace

std::vector<double> round_design(const RoundingProblem& problem) { return Rounding(problem).run(); }

}  // namespace isu::design
