// The design points of a plan design (plan_design_parts.h): the candidates at their dwells, each
// with its six readings' whitened Jacobian rows, and the information sums over them.
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "calibration/calibration_simulation.h"
#include "calibration/plan_design_parts.h"
#include "calibration/plan_information.h"
#include "models/json_fields.h"
#include "models/units.h"

namespace isu::design {
namespace {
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

}  // namespace

const std::array<Block, 6>& blocks() {
  static const std::array<Block, 6> b = {Block{gyro_index(0, 0), kGyroTermCount}, Block{gyro_index(1, 0), kGyroTermCount},
                                         Block{gyro_index(2, 0), kGyroTermCount}, Block{accel_index(0, 0), kAccelTermCount},
                                         Block{accel_index(1, 0), kAccelTermCount}, Block{accel_index(2, 0), kAccelTermCount}};
  return b;
}

std::string vector_text(const Vec3& v) {
  auto c = [](double x) {
    if (std::abs(x) < 1e-12) return std::string("0");
    return format_number(x, 3);
  };
  // Appended, not "literal" + string (GCC 12 warns falsely, -Wrestrict, on that).
  return std::string("(").append(c(v.x())).append(", ").append(c(v.y())).append(", ").append(c(v.z())).append(")");
}

PlanPosition static_position(const Vec3& up, double heading_deg) {
  PlanPosition p;
  p.T_mount = orientation_with_up(up, heading_deg * unit::kDeg);
  p.rotary_axis_body = p.T_mount.transpose() * Vec3::UnitX();
  p.name = std::string("up ").append(vector_text(up.normalized())).append(", heading ").append(format_number(heading_deg, 3)).append(" deg");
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

PointOuterProducts outer_products(const DesignMatrix& dm) {
  PointOuterProducts p;
  const Eigen::Index D = dm.cost_s.size();
  for (int b = 0; b < 6; ++b) {
    const Eigen::Index s = dm.R[std::size_t(b)].cols();
    p.size[std::size_t(b)] = s;
    p.flat[std::size_t(b)].resize(D, s * s);
    for (Eigen::Index d = 0; d < D; ++d) {
      const Eigen::VectorXd r = dm.R[std::size_t(b)].row(d).transpose();
      const Eigen::MatrixXd o = r * r.transpose();
      p.flat[std::size_t(b)].row(d) = Eigen::Map<const Eigen::RowVectorXd>(o.data(), s * s);
    }
  }
  return p;
}

std::array<Eigen::MatrixXd, 6> information_counts(const PointOuterProducts& p, const std::vector<double>& n) {
  std::array<Eigen::MatrixXd, 6> M;
  for (int b = 0; b < 6; ++b) {
    const Eigen::Index s = p.size[std::size_t(b)];
    Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(s * s);
    for (std::size_t d = 0; d < n.size(); ++d)
      if (n[d] > 0) sum.noalias() += n[d] * p.flat[std::size_t(b)].row(Eigen::Index(d));
    M[std::size_t(b)] = Eigen::Map<const Eigen::MatrixXd>(sum.data(), s, s);
  }
  return M;
}

std::vector<DesignPoint> design_points(const DesignOptions& o, const CalibrationPlan& frame, const std::vector<PlanPosition>& candidates) {
  const CaltimeSpectra* noise = o.noise ? &*o.noise : nullptr;
  // Design points: every candidate at every practical dwell (turning ones: whole turns).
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
  return pts;
}

}  // namespace isu::design
