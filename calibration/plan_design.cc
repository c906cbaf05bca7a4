#include "calibration/plan_design.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include <Eigen/Eigenvalues>

#include "calibration/calibration_simulation.h"
#include "calibration/plan_information.h"
#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/random_stream.h"
#include "models/test_table.h"
#include "models/units.h"

namespace isu {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The information is block diagonal: each reading depends on its own instrument's terms only.
struct Block {
  int first, size;
};
const std::array<Block, 6>& blocks() {
  static const std::array<Block, 6> b = {Block{gyro_index(0, 0), kGyroTermCount}, Block{gyro_index(1, 0), kGyroTermCount},
                                         Block{gyro_index(2, 0), kGyroTermCount}, Block{accel_index(0, 0), kAccelTermCount},
                                         Block{accel_index(1, 0), kAccelTermCount}, Block{accel_index(2, 0), kAccelTermCount}};
  return b;
}

// One candidate at one dwell: its six whitened Jacobian rows, each on its own block, and its cost.
struct DesignPoint {
  int candidate = 0;
  PlanPosition position;
  std::array<Eigen::VectorXd, 6> rows;  // block b's row (size 14 or 6)
  double cost_s = 0.0;
};

// A body orientation with body vector `up` up, turned by `heading` about it (T: earth U, E, N rows).
Mat3 orientation_with_up(Vec3 up, double heading_rad) {
  up.normalize();
  const Vec3 helper = std::abs(up.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
  Vec3 east = (helper - helper.dot(up) * up).normalized();
  east = std::cos(heading_rad) * east + std::sin(heading_rad) * up.cross(east);
  const Vec3 north = up.cross(east);
  Mat3 T;
  T.row(0) = up.transpose();
  T.row(1) = east.transpose();
  T.row(2) = north.transpose();
  return T;
}

std::string vector_text(const Vec3& v) {
  auto c = [](double x) {
    if (std::abs(x) < 1e-12) return std::string("0");
    return format_number(x, 3);
  };
  return "(" + c(v.x()) + ", " + c(v.y()) + ", " + c(v.z()) + ")";
}

PlanPosition static_position(const Vec3& up, double heading_deg) {
  PlanPosition p;
  p.T_mount = orientation_with_up(up, heading_deg * unit::kDeg);
  p.rotary_axis_body = p.T_mount.transpose() * Vec3::UnitX();
  p.name = "up " + vector_text(up.normalized()) + ", heading " + format_number(heading_deg, 3) + " deg";
  return p;
}

std::vector<Vec3> up_directions(const CandidateOptions& c) {
  std::vector<Vec3> out;
  if (c.axes)
    for (int a = 0; a < 3; ++a)
      for (const double s : {1.0, -1.0}) out.push_back(s * Vec3::Unit(a));
  if (c.diagonals) {
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b)
        for (const double sa : {1.0, -1.0})
          for (const double sb : {1.0, -1.0}) out.push_back((sa * Vec3::Unit(a) + sb * Vec3::Unit(b)).normalized());
    for (const double sx : {1.0, -1.0})
      for (const double sy : {1.0, -1.0})
        for (const double sz : {1.0, -1.0}) out.push_back(Vec3(sx, sy, sz).normalized());
  }
  return out;
}

// The design points as matrices: per block b the rows of every point (D x size_b), and the costs.
struct DesignMatrix {
  std::array<Eigen::MatrixXd, 6> R;
  Eigen::VectorXd cost_s;
};

DesignMatrix design_matrix(const std::vector<DesignPoint>& pts) {
  DesignMatrix m;
  const Eigen::Index D = Eigen::Index(pts.size());
  m.cost_s.resize(D);
  for (int b = 0; b < 6; ++b) m.R[std::size_t(b)].resize(D, blocks()[std::size_t(b)].size);
  for (Eigen::Index d = 0; d < D; ++d) {
    m.cost_s[d] = pts[std::size_t(d)].cost_s;
    for (int b = 0; b < 6; ++b) m.R[std::size_t(b)].row(d) = pts[std::size_t(d)].rows[std::size_t(b)].transpose();
  }
  return m;
}

// Σ w_d rows_dᵀ rows_d / cost_d per block (information per second of table time), or with
// counts instead of fractions (per_second = false: counts n_d, information Σ n_d rowsᵀrows).
std::array<Eigen::MatrixXd, 6> information(const DesignMatrix& dm, const std::vector<double>& w, bool per_second) {
  Eigen::VectorXd s = Eigen::Map<const Eigen::VectorXd>(w.data(), Eigen::Index(w.size()));
  if (per_second) s = s.cwiseQuotient(dm.cost_s);
  std::array<Eigen::MatrixXd, 6> M;
  for (int b = 0; b < 6; ++b) M[std::size_t(b)] = dm.R[std::size_t(b)].transpose() * s.asDiagonal() * dm.R[std::size_t(b)];
  return M;
}

// The same for whole repetitions n_d, summing only the points used (a rounded plan uses a few
// dozen of the hundreds): each point's outer products are formed once.
struct PointOuterProducts {
  std::vector<std::array<Eigen::MatrixXd, 6>> outer;  // per design point, per block
};

PointOuterProducts outer_products(const DesignMatrix& dm) {
  PointOuterProducts p;
  p.outer.resize(std::size_t(dm.cost_s.size()));
  for (Eigen::Index d = 0; d < dm.cost_s.size(); ++d)
    for (int b = 0; b < 6; ++b) {
      const Eigen::VectorXd r = dm.R[std::size_t(b)].row(d).transpose();
      p.outer[std::size_t(d)][std::size_t(b)] = r * r.transpose();
    }
  return p;
}

std::array<Eigen::MatrixXd, 6> information_counts(const PointOuterProducts& p, const std::vector<double>& n) {
  std::array<Eigen::MatrixXd, 6> M;
  for (int b = 0; b < 6; ++b) M[std::size_t(b)] = Eigen::MatrixXd::Zero(blocks()[std::size_t(b)].size, blocks()[std::size_t(b)].size);
  for (std::size_t d = 0; d < n.size(); ++d)
    if (n[d] > 0)
      for (int b = 0; b < 6; ++b) M[std::size_t(b)] += n[d] * p.outer[d][std::size_t(b)];
  return M;
}

// Every target's columns of W, gathered per block, with the target each belongs to.
struct TargetColumns {
  std::array<Eigen::MatrixXd, 6> W;
  std::array<std::vector<int>, 6> target;
};

TargetColumns target_columns(const std::vector<DesignTarget>& targets) {
  TargetColumns tc;
  for (int b = 0; b < 6; ++b) {
    const Block& bl = blocks()[std::size_t(b)];
    std::vector<Eigen::VectorXd> cols;
    for (std::size_t k = 0; k < targets.size(); ++k)
      for (Eigen::Index c = 0; c < targets[k].W.cols(); ++c) {
        const Eigen::VectorXd col = targets[k].W.col(c).segment(bl.first, bl.size);
        if (col.isZero(0.0)) continue;
        cols.push_back(col);
        tc.target[std::size_t(b)].push_back(int(k));
      }
    tc.W[std::size_t(b)].resize(bl.size, Eigen::Index(cols.size()));
    for (std::size_t c = 0; c < cols.size(); ++c) tc.W[std::size_t(b)].col(Eigen::Index(c)) = cols[c];
  }
  return tc;
}

// The design's state: each target's ratio h_k = tr(W_kᵀ M⁻¹ W_k) / τ_k² (for M per second, this
// is the time that target needs) and, per block, V = M⁻¹ W of all the targets' columns.
struct Evaluation {
  bool ok = false;
  std::vector<double> h;
  std::array<Eigen::MatrixXd, 6> V;
  // Per block: whether the correlation form of the information has its smallest eigenvalue at
  // or above `min_conditioning` of its largest, and (only where it has not, when asked for) the
  // direction of the smallest in the coefficients' units.
  std::array<bool, 6> conditioned{};
  std::array<Eigen::VectorXd, 6> weakest;
  bool well_conditioned() const { return std::all_of(conditioned.begin(), conditioned.end(), [](bool c) { return c; }); }
};

// The largest eigenvalue of a small positive definite matrix, by power iteration (to 1e-3: it
// only scales the conditioning margin).
double largest_eigenvalue(const Eigen::MatrixXd& A) {
  Eigen::VectorXd v = Eigen::VectorXd::Ones(A.rows()).normalized();
  double lambda = 0.0;
  for (int i = 0; i < 100; ++i) {
    const Eigen::VectorXd w = A * v;
    const double next = w.norm();
    v = w / next;
    if (std::abs(next - lambda) <= 1e-3 * next) return next;
    lambda = next;
  }
  return lambda;
}

// Whether A - shift I is positive definite (its Cholesky factor exists).
bool positive_definite_above(const Eigen::MatrixXd& A, double shift) {
  const Eigen::LLT<Eigen::MatrixXd> f(A - shift * Eigen::MatrixXd::Identity(A.rows(), A.cols()));
  return f.info() == Eigen::Success;
}

// The correlation form (unit diagonal) of a block's information and its scaling.
Eigen::MatrixXd correlation_form(const Eigen::MatrixXd& M, Eigen::VectorXd& scale) {
  scale = M.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  return scale.asDiagonal() * M * scale.asDiagonal();
}

Evaluation evaluate(const std::array<Eigen::MatrixXd, 6>& M, const std::vector<DesignTarget>& targets, const TargetColumns& tc,
                    double min_conditioning = 0.0, bool weakest = false) {
  Evaluation e;
  e.h.assign(targets.size(), 0.0);
  for (int b = 0; b < 6; ++b) {
    // Equilibrated: the terms' information differs by many orders of magnitude.
    Eigen::VectorXd scale;
    const Eigen::MatrixXd A = correlation_form(M[std::size_t(b)], scale);
    const Eigen::LLT<Eigen::MatrixXd> f(A);
    if (f.info() != Eigen::Success) return e;
    const double top = largest_eigenvalue(A);
    // Singular as the solve judges it (calibration_solve.cc: a singular value of the column-scaled
    // Jacobian below 1e-7 of the largest, an eigenvalue here below 1e-14).
    if (!positive_definite_above(A, 1e-14 * top)) return e;
    e.conditioned[std::size_t(b)] = min_conditioning <= 0.0 || positive_definite_above(A, min_conditioning * top);
    if (weakest && !e.conditioned[std::size_t(b)]) {
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A);
      e.weakest[std::size_t(b)] = scale.cwiseProduct(es.eigenvectors().col(0));
    }
    const Eigen::MatrixXd& W = tc.W[std::size_t(b)];
    if (W.cols() == 0) continue;  // no target here (and an empty solve is undefined in Eigen)
    e.V[std::size_t(b)] = scale.asDiagonal() * f.solve(scale.asDiagonal() * W);
    for (Eigen::Index c = 0; c < W.cols(); ++c) {
      const int k = tc.target[std::size_t(b)][std::size_t(c)];
      e.h[std::size_t(k)] += W.col(c).dot(e.V[std::size_t(b)].col(c)) / (targets[std::size_t(k)].sigma * targets[std::size_t(k)].sigma);
    }
  }
  e.ok = true;
  return e;
}

// The worst conditioning of a plan's blocks (smallest over largest eigenvalue of each block's
// correlation form), for the report.
double worst_conditioning(const std::array<Eigen::MatrixXd, 6>& M) {
  double worst = 1.0;
  for (const auto& m : M) {
    Eigen::VectorXd scale;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(correlation_form(m, scale));
    worst = std::min(worst, es.eigenvalues()[0] / es.eigenvalues()[es.eigenvalues().size() - 1]);
  }
  return worst;
}

// -∂h_k/∂w_d summed with weights λ_k: Σ_k λ_k ‖rows_d V_k‖² / (τ_k² cost_d).
std::vector<double> descent(const DesignMatrix& dm, const Evaluation& e, const std::vector<double>& lambda,
                            const std::vector<DesignTarget>& targets, const TargetColumns& tc, bool per_second) {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(dm.cost_s.size());
  for (int b = 0; b < 6; ++b) {
    if (tc.W[std::size_t(b)].cols() == 0) continue;
    Eigen::VectorXd weight(tc.W[std::size_t(b)].cols());
    for (Eigen::Index c = 0; c < weight.size(); ++c) {
      const int k = tc.target[std::size_t(b)][std::size_t(c)];
      weight[c] = lambda[std::size_t(k)] / (targets[std::size_t(k)].sigma * targets[std::size_t(k)].sigma);
    }
    const Eigen::MatrixXd Y = dm.R[std::size_t(b)] * e.V[std::size_t(b)];
    g.noalias() += Y.cwiseAbs2() * weight;
  }
  if (per_second) g = g.cwiseQuotient(dm.cost_s);
  return std::vector<double>(g.data(), g.data() + g.size());
}

double p_norm(const std::vector<double>& h, double p) {
  const double top = *std::max_element(h.begin(), h.end());
  double s = 0.0;
  for (const double v : h) s += std::pow(v / top, p);
  return top * std::pow(s, 1.0 / p);
}

std::vector<double> p_weights(const std::vector<double>& h, double p) {
  const double top = *std::max_element(h.begin(), h.end());
  std::vector<double> l(h.size());
  double s = 0.0;
  for (std::size_t k = 0; k < h.size(); ++k) s += l[k] = std::pow(h[k] / top, p - 1.0);
  for (auto& v : l) v /= s;
  return l;
}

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
  if (!(clock_hz > 0.0)) return fail("DesignOptions.clock_hz: " + format_number(clock_hz) + "; allowed: above 0");
  if (targets.empty() && !total_time_s) return fail("DesignOptions.targets: none, and no total time; allowed: at least one target, or a total time");
  if (total_time_s && !(*total_time_s > 0.0 && *total_time_s <= max_total_time_s))
    return fail("DesignOptions.total_time_s: " + format_number(total_time_s.value_or(0.0)) + " s; allowed: above 0, up to " +
                format_number(max_total_time_s) + " s");
  for (const auto& t : targets)
    if (!(t.sigma > 0.0) || t.W.rows() != kCoefficientCount) return fail("DesignOptions.targets: " + t.name + " has no valid one-sigma");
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

  // Design points: every candidate at every practical dwell (turning ones: whole turns).
  const std::vector<PlanPosition> candidates = candidate_positions(o);
  std::vector<DesignPoint> pts;
  NoiseSigmaMemo memo;
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    std::vector<std::pair<double, int>> dwell;  // data time, turns
    if (candidates[c].rate_rad_s == 0.0) {
      for (const double d : o.candidates.dwell_s) dwell.push_back({d, 0});
    } else {
      const double period = 2.0 * kPi / std::abs(candidates[c].rate_rad_s);
      for (const int n : o.candidates.turns)
        if (n * period <= o.table.max_dwell_s) dwell.push_back({n * period, n});
    }
    for (const auto& [t, turns] : dwell) {
      DesignPoint dp;
      dp.candidate = int(c);
      dp.position = candidates[c];
      dp.position.data_time_s = t;
      dp.position.turns = turns;
      const ReadingJacobian J = position_jacobian(frame, dp.position, o.spec, noise, o.quantization, &memo);
      for (int b = 0; b < 6; ++b) dp.rows[std::size_t(b)] = J.row(b).segment(blocks()[std::size_t(b)].first, blocks()[std::size_t(b)].size).transpose();
      dp.cost_s = t + o.table.move_s + o.table.settle_s;
      pts.push_back(std::move(dp));
    }
  }
  // In a canonical order (orientation, rate, dwell), so that the design, rounding included, does
  // not depend on the order the candidates were given in.
  auto key = [](const DesignPoint& d) {
    std::array<double, 11> k{};
    for (int i = 0; i < 9; ++i) k[std::size_t(i)] = std::round(d.position.T_mount(i / 3, i % 3) * 1e12) / 1e12;
    k[9] = d.position.rate_rad_s;
    k[10] = d.position.data_time_s;
    return k;
  };
  std::stable_sort(pts.begin(), pts.end(), [&](const DesignPoint& a, const DesignPoint& b) { return key(a) < key(b); });
  {
    // Candidates renumbered in the same order.
    std::map<int, int> renumber;
    for (auto& d : pts) {
      const auto it = renumber.emplace(d.candidate, int(renumber.size())).first;
      d.candidate = it->second;
    }
  }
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
  std::vector<DesignTarget> targets = o.targets;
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

  // The relaxation: multiplicative updates on the simplex, p-norm (p rising to 256) of the ratios
  // for targets, their sum (p = 1, A-optimal) for a fixed time.
  std::vector<double> w(D, 1.0 / double(D));
  double best_time = INFINITY, lower = 0.0;
  std::vector<double> best_w = w;
  int iterations = 0;
  const std::vector<double> powers = fixed_time ? std::vector<double>{1.0} : std::vector<double>{1.0, 4.0, 16.0, 64.0, 256.0};
  const int per_stage = std::max(10, o.max_iterations / int(powers.size()));
  for (const double p : powers) {
    if (!fixed_time && std::isfinite(best_time) && best_time - lower <= 1e-3 * best_time) break;
    Evaluation e = evaluate(information(dm, w, true), targets, tc);
    for (int it = 0; it < per_stage && e.ok; ++it, ++iterations) {
      const double phi = fixed_time ? std::accumulate(e.h.begin(), e.h.end(), 0.0) : p_norm(e.h, p);
      const std::vector<double> lambda = fixed_time ? std::vector<double>(e.h.size(), 1.0) : p_weights(e.h, p);
      const std::vector<double> g = descent(dm, e, lambda, targets, tc, true);
      // ψ = Σ λ_k h_k is homogeneous of degree -1 in w, so Σ_d w_d g_d = ψ, and its minimum over
      // the simplex is at least 2ψ - max_d g_d (convexity); for targets, max_k h_k >= ψ's minimum.
      double psi = 0.0;
      for (std::size_t k = 0; k < e.h.size(); ++k) psi += lambda[k] * e.h[k];
      const double gmax = *std::max_element(g.begin(), g.end());
      lower = std::max(lower, 2.0 * psi - gmax);
      const double value = fixed_time ? phi : *std::max_element(e.h.begin(), e.h.end());
      if (value < best_time) best_time = value, best_w = w;
      if (gmax <= psi * (1.0 + 1e-6)) break;  // optimal for this stage
      // Certified to within 0.1 % of the best possible: the rounding cannot use more.
      if (!fixed_time && std::isfinite(best_time) && best_time - lower <= 1e-3 * best_time) break;
      // w_d <- w_d (g_d / ψ)^(1/2): the classic multiplicative step (monotone for A-optimality);
      // halved towards w while it does not lower the stage's objective.
      std::vector<double> next(D);
      double sum = 0.0;
      for (std::size_t d = 0; d < D; ++d) sum += next[d] = w[d] * std::sqrt(std::max(g[d], 0.0) / psi);
      for (auto& v : next) v /= sum;
      for (int half = 0; half < 30; ++half) {
        Evaluation en = evaluate(information(dm, next, true), targets, tc);
        const double phin = en.ok ? (fixed_time ? std::accumulate(en.h.begin(), en.h.end(), 0.0) : p_norm(en.h, p)) : INFINITY;
        if (phin <= phi) {
          w = next;
          e = std::move(en);
          break;
        }
        for (std::size_t d = 0; d < D; ++d) next[d] = 0.5 * (next[d] + w[d]);
      }
    }
  }
  // For targets the bound above is on the weighted sum; the plain maximum's minimum is at least it.
  DesignResult res;
  res.candidates = int(candidates.size());
  res.design_points = int(D);
  res.iterations = iterations;

  if (!fixed_time) {
    res.relaxed_time_s = best_time;
    res.lower_bound_s = std::min(lower, best_time);
    if (best_time > o.max_total_time_s) {
      // The floor: the best each target can reach in the longest allowed time, on the best design.
      const Evaluation e = evaluate(information(dm, best_w, true), targets, tc);
      std::size_t worst = 0;
      for (std::size_t k = 0; k < e.h.size(); ++k)
        if (e.h[k] > e.h[worst]) worst = k;
      const auto& t = targets[worst];
      const double floor = t.sigma * std::sqrt(e.h[worst] / o.max_total_time_s);
 const std::string field = t.text.empty() ? "the prior one-sigma of " + t.name + " (--prior-targets)" : t.field + " " + t.text;
      throw InputError(field, "the one-sigma of " + t.name + " cannot reach " + format_number(t.sigma / t.unit_si) + " " +
                                               t.unit + " within " + format_number(o.max_total_time_s / 3600.0) +
                                               " h of table time (--max-total-time) from these candidates and data times: its floor there is " +
                                               format_number(floor / t.unit_si) + " " + t.unit + "; allowed: a target at or above the floor, a longer "
                                               "--max-total-time, or longer data times");
    }
  }
  const double T = fixed_time ? *o.total_time_s : best_time;
  if (fixed_time) res.relaxed_time_s = res.lower_bound_s = T;  // the time is given; the report says what it buys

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
  auto violation = [&](const std::vector<double>& c) {  // targets: 1 or below when met
    const Evaluation e = evaluate(information_counts(outer, c), targets, tc, o.min_conditioning);
    return met(e) ? *std::max_element(e.h.begin(), e.h.end()) : INFINITY;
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
  const std::vector<double> ones(targets.size(), 1.0);
  // Greedy additions: the repetition that helps most per second (the gradient of the p-weighted
  // ratios), until the targets are met (or, for a fixed time, until nothing more fits).
  for (int guard = 0; guard < 100000; ++guard) {
    const Evaluation e = evaluate(information_counts(outer, n), targets, tc, o.min_conditioning, true);
    if (!fixed_time && met(e)) break;
    std::size_t pick = D;
    double best = -1.0;
    auto fits = [&](std::size_t d) { return !fixed_time || cost(n) + pts[d].cost_s <= T * (1.0 + 1e-9); };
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
          if (g[d] / pts[d].cost_s > best) best = g[d] / pts[d].cost_s, pick = d;
      }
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
      if (cost(m) < cost(n)) n = m;
      break;
    }
    std::vector<double> rich(D, 0.0);
    for (const auto& [c, d] : shortest) rich[d] = 1.0;
    const std::vector<double> m = round_from(rich);
    if (cost(m) < cost(n)) n = m;
    for (double factor = 1.0; factor < 1e3; factor *= 1.25) {
      const std::vector<double> s0 = equivalent_start(factor);
      if (violation(s0) > 1.0) continue;
      const std::vector<double> q = round_from(s0);
      if (cost(q) < cost(n)) n = q;
      break;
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
  const Evaluation final_eval = evaluate(information_counts(outer, n), targets, tc);
  res.conditioning = final_eval.ok ? worst_conditioning(information_counts(outer, n)) : 0.0;
  if (!final_eval.ok) throw GeometryError("the rounded plan does not observe every coefficient; allowed: a longer total time");

  // The plan, positions in candidate order, then by dwell.
  res.plan = frame;
  res.plan.name = "designed plan";
  nlohmann::json positions = nlohmann::json::array();
  std::map<std::string, int> used;
  for (std::size_t d = 0; d < D; ++d)
    for (int r = 0; r < int(n[d]); ++r) {
      PlanPosition p = pts[d].position;
      const std::string base = p.name + (p.turns ? ", " + std::to_string(p.turns) + " turns" : ", " + format_number(p.data_time_s) + " s");
      const int k = ++used[base];
      p.name = base + (k > 1 ? " #" + std::to_string(k) : "");
      nlohmann::json j;
      j["name"] = p.name;
      nlohmann::json T3 = nlohmann::json::array();
      for (int row = 0; row < 3; ++row) T3.push_back({p.T_mount(row, 0), p.T_mount(row, 1), p.T_mount(row, 2)});
      j["T"] = T3;
      if (p.rate_rad_s != 0.0) j["rotation"] = {{"rate", format_number(p.rate_rad_s / unit::kDeg, 12) + " deg/s"}, {"turns", p.turns}};
      else j["data_time"] = format_number(p.data_time_s, 12) + " s";
      positions.push_back(j);
      res.plan.positions.push_back(p);
    }
  res.total_time_s = cost(n);
  nlohmann::json plan;
  plan["schema"] = "isu.plan/1";
  plan["name"] = "designed plan";
  plan["comment"] = "Designed by isu design-plan: " + std::to_string(res.plan.positions.size()) + " positions, " +
                    format_number(res.total_time_s / 3600.0, 4) + " h of table time with moves and settling (" +
                    format_number(o.table.move_s + o.table.settle_s) + " s a position).";
  plan["latitude_deg"] = o.earth.latitude_rad / unit::kDeg;
  plan["gravity"] = format_number(o.earth.gravity_m_s2, 12) + " m/s^2";
  plan["earth_rate"] = format_number(o.earth.earth_rate_rad_s / unit::kDegPerHour, 12) + " deg/h";
  plan["clock"] = format_number(o.clock_hz, 12) + " Hz";
  plan["positions"] = positions;
  res.plan_json = plan;
  // Parsed back, so that the positions are exactly what simulate-calibration and calibrate read.
  res.plan = parse_calibration_plan(plan, "designed plan");

  const Eigen::MatrixXd C = predicted_covariance(res.plan, o.spec, noise, o.quantization);
  res.predicted_sigma = C.diagonal().cwiseMax(0.0).cwiseSqrt();
  for (const auto& t : o.targets) {
    const double var = (t.W.transpose() * C * t.W).trace();
    res.targets.push_back({t.name, t.unit, t.sigma / t.unit_si, std::sqrt(std::max(var, 0.0)) / t.unit_si});
  }
  return res;
}

}  // namespace isu
