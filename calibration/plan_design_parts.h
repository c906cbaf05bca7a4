#pragma once
// The parts of design_plan() (plan_design.h), each in its own file: the design points and their
// information (plan_design_points.cc), the targets' evaluation (plan_design_evaluation.cc), the
// relaxation with its Lagrangian lower bound (plan_design_relaxation.cc) and the rounding to whole
// positions (plan_design_rounding.cc). Internal to the calibration library.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "calibration/plan_design.h"

namespace isu::design {

constexpr double kPi = 3.14159265358979323846;

// --- design points (plan_design_points.cc) ---
// The information is block diagonal: each reading depends on its own instrument's terms only.
struct Block {
  int first, size;
};
const std::array<Block, 6>& blocks();

// One candidate at one dwell: its six whitened Jacobian rows, each on its own block, and its cost.
struct DesignPoint {
  int candidate = 0;
  PlanPosition position;
  std::array<Eigen::VectorXd, 6> rows;  // block b's row (size 14 or 6)
  double cost_s = 0.0;
};

// A static position with body vector `up` up, at `heading_deg`; the candidates' up directions.
PlanPosition static_position(const Vec3& up, double heading_deg);
std::vector<Vec3> up_directions(const CandidateOptions& c);
std::string vector_text(const Vec3& v);

// Every candidate at every practical dwell (turning ones: whole turns), whitened by the readings'
// noise, in a canonical order (orientation, rate, dwell) with the candidates renumbered in it.
std::vector<DesignPoint> design_points(const DesignOptions& o, const CalibrationPlan& frame, const std::vector<PlanPosition>& candidates);

// The design points as matrices: per block b the rows of every point (D x size_b), and the costs.
struct DesignMatrix {
  std::array<Eigen::MatrixXd, 6> R;
  Eigen::VectorXd cost_s;
};
DesignMatrix design_matrix(const std::vector<DesignPoint>& pts);
// Σ w_d rows_dᵀ rows_d / cost_d per block (information per second of table time), or with
// counts instead of fractions (per_second = false: counts n_d, information Σ n_d rowsᵀrows).
std::array<Eigen::MatrixXd, 6> information(const DesignMatrix& dm, const std::vector<double>& w, bool per_second);
// The same for whole repetitions n_d, summing only the points used (a rounded plan uses a few
// dozen of the hundreds): each point's outer products are formed once.
struct PointOuterProducts {
  // Per block b, one row per design point: its rows_dᵀ rows_d flattened (size_b² columns), so that a
  // plan's sum runs over contiguous memory.
  std::array<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>, 6> flat;
  std::array<Eigen::Index, 6> size{};  // size_b
};
PointOuterProducts outer_products(const DesignMatrix& dm);
std::array<Eigen::MatrixXd, 6> information_counts(const PointOuterProducts& p, const std::vector<double>& n);

// --- evaluation (plan_design_evaluation.cc) ---
// Every target's columns of W, gathered per block, with the target each belongs to.
struct TargetColumns {
  std::array<Eigen::MatrixXd, 6> W;
  std::array<std::vector<int>, 6> target;
};
TargetColumns target_columns(const std::vector<DesignTarget>& targets);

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
  bool well_conditioned() const;
};
Evaluation evaluate(const std::array<Eigen::MatrixXd, 6>& M, const std::vector<DesignTarget>& targets, const TargetColumns& tc,
                    double min_conditioning = 0.0, bool weakest = false);
// The worst conditioning of a plan's blocks (smallest over largest eigenvalue of each block's
// correlation form), for the report.
double worst_conditioning(const std::array<Eigen::MatrixXd, 6>& M);
// -∂h_k/∂w_d summed with weights λ_k: Σ_k λ_k ‖rows_d V_k‖² / (τ_k² cost_d).
std::vector<double> descent(const DesignMatrix& dm, const Evaluation& e, const std::vector<double>& lambda,
                            const std::vector<DesignTarget>& targets, const TargetColumns& tc, bool per_second);
double p_norm(const std::vector<double>& h, double p);
std::vector<double> p_weights(const std::vector<double>& h, double p);

// --- relaxation (plan_design_relaxation.cc) ---
struct Relaxation {
  std::vector<double> w;     // the best design found: fractions of the table time per design point
  double best_time = 0.0;    // its time (targets) or objective (a fixed time)
  double lower_bound = 0.0;  // targets: no design of these points meets them in less (a Lagrangian bound)
  int iterations = 0;
};
Relaxation relax(const DesignMatrix& dm, const std::vector<DesignTarget>& targets, const TargetColumns& tc, bool fixed_time,
                 int max_iterations);

// --- rounding (plan_design_rounding.cc) ---
struct RoundingProblem {
  const DesignOptions& options;
  const std::vector<DesignPoint>& pts;
  const DesignMatrix& dm;
  const PointOuterProducts& outer;
  const std::array<Eigen::VectorXd, 6>& column_scale;  // the design-wide scale of each coefficient
  const std::vector<DesignTarget>& targets;
  const TargetColumns& tc;
  bool fixed_time;
  double T;                           // the relaxation's time, or the fixed time
  const std::vector<double>& best_w;  // the relaxation's design
};
// Whole repetitions n_d of each design point.
std::vector<double> round_design(const RoundingProblem& problem);

}  // namespace isu::design
