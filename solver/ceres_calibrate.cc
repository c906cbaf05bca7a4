// The calibration solve by Ceres (Levenberg-Marquardt on autodiff cost functors; the covariance from
// the QR of the Jacobian at the fit), compiled into the solver module (solver/README.md), which only the commands that
// solve load. calibration/calibration_solve.cc forwards isu::calibrate here.
#include "solver/ceres_solvers.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <ceres/ceres.h>

#include "calibration/calibration_model.h"
#include "calibration/calibration_simulation.h"
#include "calibration/least_squares_covariance.h"
#include "models/input_error.h"
#include "models/units.h"
#include "models/version.h"

namespace isu {
namespace {

// Parameters are in display units (deg/h, deg/h/g, ...): well scaled for the solver and
// the covariance comes out in the units users read.
// The solver's unknowns are p = c_display / scale, with scales that equilibrate the Jacobian's
// columns (the terms differ by twenty orders of magnitude in their effect on a count).
struct GyroCountResidual {
  const PositionEnvironment* env;
  const InstrumentSpec* inst;
  int k;
  double dt, measured, sigma;
  const double* scale;  // kGyroTermCount: display units per unknown
  template <typename T>
  bool operator()(const T* p, T* r) const {
    GyroCoefficients<T> c;
    for (int t = 0; t < kGyroTermCount; ++t) c[t] = p[t] * T(scale[t] * gyro_terms()[std::size_t(t)].display_unit_si);
    r[0] = (predicted_gyro_pulses(*env, *inst, k, c, dt) - T(measured)) / T(sigma);
    return true;
  }
};

struct AccelCountResidual {
  const PositionEnvironment* env;
  const InstrumentSpec* inst;
  int k;
  double dt, measured, sigma;
  const double* scale;
  template <typename T>
  bool operator()(const T* p, T* r) const {
    AccelCoefficients<T> c;
    for (int t = 0; t < kAccelTermCount; ++t) c[t] = p[t] * T(scale[t] * accel_terms()[std::size_t(t)].display_unit_si);
    r[0] = (predicted_accel_difference(*env, *inst, k, c, dt) - T(measured)) / T(sigma);
    return true;
  }
};

bool group_estimated(const std::vector<std::string>& groups, const TermInfo& info) {
  return groups.empty() || std::find(groups.begin(), groups.end(), info.group) != groups.end();
}

struct Problem {
  std::unique_ptr<ceres::Problem> problem;
  std::vector<double*> blocks;  // gyro 1..3 (14), accelerometer 1..3 (6)
  std::vector<ceres::ResidualBlockId> residual_ids;
  std::vector<ResidualEntry> labels;
};

Problem build(const CalibrationReadings& rd, const std::vector<PositionEnvironment>& envs, const std::vector<double>& dts,
              const std::vector<ReadingSigmas>& sig, Eigen::VectorXd& x, const Eigen::VectorXd& scale,
              const std::vector<bool>& held, bool robust) {
  Problem P;
  ceres::Problem::Options po;
  P.problem = std::make_unique<ceres::Problem>(po);
  for (int k = 0; k < 3; ++k) P.blocks.push_back(x.data() + gyro_index(k, 0));
  for (int k = 0; k < 3; ++k) P.blocks.push_back(x.data() + accel_index(k, 0));
  for (std::size_t i = 0; i < rd.positions.size(); ++i) {
    const auto& pr = rd.positions[i];
    for (int k = 0; k < 3; ++k) {
      auto* g = new ceres::AutoDiffCostFunction<GyroCountResidual, 1, kGyroTermCount>(
          new GyroCountResidual{&envs[i], &rd.instrument, k, dts[i], pr.gyro_pulses[std::size_t(k)], sig[i].gyro[std::size_t(k)],
                                scale.data() + gyro_index(k, 0)});
      P.residual_ids.push_back(P.problem->AddResidualBlock(g, robust ? new ceres::HuberLoss(3.0) : nullptr, P.blocks[std::size_t(k)]));
      P.labels.push_back({pr.name, "gyro" + std::to_string(k + 1), 0, 0});
      const double diff = pr.accel_n2[std::size_t(k)] - pr.accel_n1[std::size_t(k)];
      auto* a = new ceres::AutoDiffCostFunction<AccelCountResidual, 1, kAccelTermCount>(
          new AccelCountResidual{&envs[i], &rd.instrument, k, dts[i], diff, sig[i].accel[std::size_t(k)],
                                 scale.data() + accel_index(k, 0)});
      P.residual_ids.push_back(P.problem->AddResidualBlock(a, robust ? new ceres::HuberLoss(3.0) : nullptr, P.blocks[std::size_t(3 + k)]));
      P.labels.push_back({pr.name, "accelerometer" + std::to_string(k + 1), 0, 0});
    }
  }
  for (int b = 0; b < 6; ++b) {
    const int first = b < 3 ? gyro_index(b, 0) : accel_index(b - 3, 0);
    const int size = b < 3 ? int(kGyroTermCount) : int(kAccelTermCount);
    std::vector<int> constant;
    for (int t = 0; t < size; ++t)
      if (held[std::size_t(first + t)]) constant.push_back(t);
    if (int(constant.size()) == size) P.problem->SetParameterBlockConstant(P.blocks[std::size_t(b)]);
    else if (!constant.empty()) P.problem->SetManifold(P.blocks[std::size_t(b)], new ceres::SubsetManifold(size, constant));
  }
  return P;
}

// Dense Jacobian (whitened) over the free coefficients, flat order.
Eigen::MatrixXd dense_jacobian(Problem& P, const std::vector<bool>& held) {
  ceres::Problem::EvaluateOptions eo;
  for (double* b : P.blocks)
    if (!P.problem->IsParameterBlockConstant(b)) eo.parameter_blocks.push_back(b);
  ceres::CRSMatrix crs;
  P.problem->Evaluate(eo, nullptr, nullptr, nullptr, &crs);
  // Map the evaluated columns (tangent space of each non-constant block) back to flat indices.
  std::vector<int> flat_of_col;
  for (int b = 0; b < 6; ++b) {
    if (P.problem->IsParameterBlockConstant(P.blocks[std::size_t(b)])) continue;
    const int first = b < 3 ? gyro_index(b, 0) : accel_index(b - 3, 0);
    const int size = b < 3 ? int(kGyroTermCount) : int(kAccelTermCount);
    for (int t = 0; t < size; ++t)
      if (!held[std::size_t(first + t)]) flat_of_col.push_back(first + t);
  }
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, kCoefficientCount);
  for (int r = 0; r < crs.num_rows; ++r)
    for (int idx = crs.rows[std::size_t(r)]; idx < crs.rows[std::size_t(r) + 1]; ++idx)
      J(r, flat_of_col[std::size_t(crs.cols[std::size_t(idx)])]) = crs.values[std::size_t(idx)];
  return J;
}

// The columns `free` of J (J itself, moved, when every coefficient is free).
Eigen::MatrixXd free_columns(Eigen::MatrixXd J, const std::vector<int>& free) {
  if (int(free.size()) == J.cols()) return J;
  Eigen::MatrixXd out(J.rows(), Eigen::Index(free.size()));
  for (std::size_t c = 0; c < free.size(); ++c) out.col(Eigen::Index(c)) = J.col(free[c]);
  return out;
}

// Coefficients in the null space of the (column-scaled) Jacobian: those with no effect at all,
// and those whose share of the null space (the diagonal of its projector) exceeds 0.1.
std::vector<int> unobservable(const Eigen::MatrixXd& J, const std::vector<bool>& held) {
  std::vector<int> free;
  for (int i = 0; i < kCoefficientCount; ++i)
    if (!held[std::size_t(i)]) free.push_back(i);
  if (free.empty() || J.rows() == 0) return free;  // nothing left to decompose (an empty SVD crashes)
  Eigen::MatrixXd A(J.rows(), int(free.size()));
  std::vector<int> out;
  for (std::size_t c = 0; c < free.size(); ++c) {
    A.col(int(c)) = J.col(free[c]);
    const double n = A.col(int(c)).norm();
    if (n == 0.0) out.push_back(free[c]);
    else A.col(int(c)) /= n;
  }
  if (!out.empty()) return out;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  int rank = 0;
  while (rank < s.size() && s[rank] > 1e-7 * s[0]) ++rank;
  const Eigen::MatrixXd null = svd.matrixV().rightCols(A.cols() - rank);
  for (int c = 0; c < A.cols(); ++c)
    if (null.row(c).squaredNorm() > 0.1) out.push_back(free[std::size_t(c)]);
  return out;
}

// The readout model is linear in the coefficients but for the products of terms (scale factor
// times the rest, dynamic coupling times the turning rate times a misalignment), so a few exact
// Gauss-Newton steps from the nominal start land next to the optimum, where Levenberg-Marquardt
// then converges in a few iterations. From the nominal itself it does not always: on a plan with
// few readings per coefficient its first steps along the products' valley raise the cost 1e4-fold
// and it crawls. Each step is kept only if it lowers the cost; the solve that follows is the same.
// J_start: the Jacobian at x (held columns ignored).
void gauss_newton_start(Problem& P, const std::vector<bool>& held, Eigen::VectorXd& x, const Eigen::MatrixXd& J_start) {
  auto cost_at = [&]() {
    double c = 0.0;
    ceres::Problem::EvaluateOptions eo;
    eo.apply_loss_function = false;
    P.problem->Evaluate(eo, &c, nullptr, nullptr, nullptr);
    return c;
  };
  std::vector<int> free;
  for (int i = 0; i < kCoefficientCount; ++i)
    if (!held[std::size_t(i)]) free.push_back(i);
  double cost = cost_at();
  for (int step = 0; step < 3; ++step) {
    std::vector<double> r;
    ceres::Problem::EvaluateOptions eo;
    eo.apply_loss_function = false;
    P.problem->Evaluate(eo, nullptr, &r, nullptr, nullptr);
    Eigen::MatrixXd J = free_columns(step == 0 ? J_start : dense_jacobian(P, held), free);
    // In place: J is not needed after (a large plan's Jacobian is megabytes; copies were a sixth of its solve).
    const Eigen::ColPivHouseholderQR<Eigen::Ref<Eigen::MatrixXd>> qr(J);
    const Eigen::VectorXd dp = qr.solve(-Eigen::Map<const Eigen::VectorXd>(r.data(), Eigen::Index(r.size())));
    if (!dp.allFinite()) return;
    const Eigen::VectorXd before = x;
    // The full step, or the first of its halves that lowers the cost.
    double next = cost, fraction = 1.0;
    for (int half = 0; half < 6; ++half, fraction *= 0.5) {
      for (std::size_t c = 0; c < free.size(); ++c) x[free[c]] = before[free[c]] + fraction * dp[Eigen::Index(c)];
      next = cost_at();
      if (next < cost) break;
    }
    if (!(next < cost)) {
      x = before;
      return;
    }
    const bool converged = cost - next < 1e-10 * cost;
    cost = next;
    if (converged) return;
  }
}

// --- The steps of the solve, in order. ---

// Each position's environment, data time and reading one-sigmas (the whitening): the noise model's,
// or, for readings reduced from a raw log, the noise measured from the samples.
struct Whitening {
  std::vector<PositionEnvironment> envs;
  std::vector<double> dts;
  std::vector<ReadingSigmas> sig;
};
Whitening whitening(const CalibrationReadings& rd, bool quantization) {
  const auto& plan = rd.plan;
  Whitening w;
  const std::optional<CaltimeSpectra>& spectra = rd.spectra;  // parsed with the readings: the solve parses nothing
  NoiseSigmaMemo memo;
  for (std::size_t i = 0; i < plan.positions.size(); ++i) {
    w.envs.push_back(position_environment(plan, plan.positions[i]));
    w.dts.push_back(rd.positions[i].clock_counts / plan.clock_hz);
    w.sig.push_back(reading_sigmas(plan, plan.positions[i], rd.instrument, spectra ? &*spectra : nullptr, quantization, w.dts.back(), &memo));
    const PositionReadings& pr = rd.positions[i];
    if (pr.gyro_sigma_counts && pr.accel_sigma_counts)
      for (std::size_t k = 0; k < 3; ++k) {
        w.sig.back().gyro[k] = std::sqrt((*pr.gyro_sigma_counts)[k] * (*pr.gyro_sigma_counts)[k] + 1e-12);
        w.sig.back().accel[k] = std::sqrt((*pr.accel_sigma_counts)[k] * (*pr.accel_sigma_counts)[k] + 1e-12);
      }
  }
  return w;
}

// The coefficients the plan's "estimate" leaves out, held at their nominal values.
void hold_what_the_plan_does_not_estimate(const CalibrationPlan& plan, CalibrationResult& res) {
  res.held.assign(kCoefficientCount, false);
  res.held_reason.assign(kCoefficientCount, "");
  for (int i = 0; i < kCoefficientCount; ++i) {
    const bool gyro = i < kInstrumentsPerKind * kGyroTermCount;
    if (!group_estimated(gyro ? plan.estimate_gyro : plan.estimate_accelerometer, coefficient_info(i))) {
      res.held[std::size_t(i)] = true;
      res.held_reason[std::size_t(i)] = "not estimated by the plan";
    }
  }
}

// The start: the nominal values (the prior) of the instrument description, the unknowns
// equilibrated with the column norms of the Jacobian there (x = c / scale). J_start is that Jacobian
// in the equilibrated unknowns (the nominal one times the scales), for the observability test and
// the first Gauss-Newton step, which so need no evaluation of their own; left empty under the robust
// loss, which changes the Jacobian wherever a residual is beyond its scale.
struct Start {
  Eigen::VectorXd x, scale;
  Eigen::MatrixXd J_start;
};
Start equilibrated_start(const CalibrationReadings& rd, const Whitening& w, bool robust) {
  Start s;
  Eigen::VectorXd nominal(kCoefficientCount);
  s.scale = Eigen::VectorXd::Ones(kCoefficientCount);
  for (int i = 0; i < kCoefficientCount; ++i) nominal[i] = rd.instrument.nominal[i] / coefficient_info(i).display_unit_si;
  s.x = nominal;
  std::vector<bool> none(kCoefficientCount, false);
  Problem P = build(rd, w.envs, w.dts, w.sig, s.x, s.scale, none, false);
  const Eigen::MatrixXd J = dense_jacobian(P, none);
  for (int i = 0; i < kCoefficientCount; ++i) {
    const double n = J.col(i).norm();
    if (n > 0.0) s.scale[i] = 1.0 / n;
  }
  s.x = nominal.cwiseQuotient(s.scale);
  if (!robust) s.J_start = J * s.scale.asDiagonal();
  return s;
}

// The problem over the coefficients the plan observes: an unobservable one is refused (GeometryError
// naming it) or, with hold_unobservable, held and the test repeated.
Problem observable_problem(const CalibrationReadings& rd, const Whitening& w, Start& s, const SolveOptions& opt, CalibrationResult& res) {
  const auto& plan = rd.plan;
  Problem P;
  for (int attempt = 0;; ++attempt) {
    if (std::count(res.held.begin(), res.held.end(), false) == 0) break;  // all held: refused below
    P = build(rd, w.envs, w.dts, w.sig, s.x, s.scale, res.held, opt.robust);
    if (attempt > 0 || s.J_start.size() == 0) s.J_start = dense_jacobian(P, res.held);
    const std::vector<int> bad = unobservable(s.J_start, res.held);
    if (bad.empty()) break;
    if (!opt.hold_unobservable || attempt == kCoefficientCount) {
      std::string names;
      for (int i : bad) names += (names.empty() ? "" : ", ") + coefficient_name(i);
      throw GeometryError("the plan \"" + excerpt(plan.name) + "\" does not observe " + std::to_string(bad.size()) +
                          " coefficient(s): " + names +
                          "; add positions that excite them, list only the groups it can estimate in the plan's \"estimate\", "
                          "or set SolveOptions.hold_unobservable to hold them at their nominal values");
    }
    for (int i : bad) {
      res.held[std::size_t(i)] = true;
      res.held_reason[std::size_t(i)] = "unobservable in this plan";
    }
  }
  if (std::count(res.held.begin(), res.held.end(), false) == 0)
    throw GeometryError("the plan \"" + excerpt(plan.name) + "\" observes none of the coefficients it estimates (" +
                        std::to_string(plan.positions.size()) +
                        " position(s)); add positions in other orientations, or rotations, that excite them");
  return P;
}

// Ceres from the Gauss-Newton start; NotConvergedError when it ends without convergence.
void solve_with_ceres(Problem& P, const SolveOptions& opt, const std::string& plan_name, CalibrationResult& res) {
  ceres::Solver::Options so;
  so.linear_solver_type =
      opt.linear_solver == SolveOptions::LinearSolver::kDenseQr ? ceres::DENSE_QR : ceres::DENSE_NORMAL_CHOLESKY;
  so.max_num_iterations = opt.max_iterations;
  so.function_tolerance = opt.function_tolerance;
  so.gradient_tolerance = opt.gradient_tolerance;
  so.parameter_tolerance = opt.parameter_tolerance;
  so.num_threads = opt.threads;
  so.logging_type = ceres::SILENT;  // isu reports how the solve ended itself
  ceres::Solver::Summary summary;
  ceres::Solve(so, P.problem.get(), &summary);
  res.solver_report = summary.BriefReport();
  res.iterations = int(summary.iterations.size());
  if (summary.termination_type != ceres::CONVERGENCE)
    throw NotConvergedError("the calibration solve of the plan \"" + excerpt(plan_name) + "\" did not converge (" +
                            (summary.termination_type == ceres::NO_CONVERGENCE ? "no convergence" : "failure") + " after " +
                            std::to_string(res.iterations) + " iterations: " + excerpt(summary.message) +
                            "); raise SolveOptions.max_iterations (now " + std::to_string(opt.max_iterations) +
                            ") or relax its tolerances, or check the readings against their plan");
  res.termination = "convergence";
}

// Residuals per position and sensor, in counts and normalised, and the fit's chi-square.
void residuals_at_the_fit(Problem& P, const Whitening& w, CalibrationResult& res) {
  double cost = 0.0;
  std::vector<double> r;
  ceres::Problem::EvaluateOptions eo;
  eo.apply_loss_function = false;
  P.problem->Evaluate(eo, &cost, &r, nullptr, nullptr);
  for (std::size_t i = 0; i < r.size(); ++i) {
    ResidualEntry e = P.labels[i];
    const std::size_t pos = i / 6, k = (i % 6) / 2;
    const double s = (i % 2 == 0) ? w.sig[pos].gyro[k] : w.sig[pos].accel[k];
    e.normalized = -r[i];  // measured - predicted
    e.residual_counts = -r[i] * s;
    res.residuals.push_back(e);
    res.chi2 += r[i] * r[i];
  }
  res.residual_count = int(r.size());
  res.degrees_of_freedom = res.residual_count - int(std::count(res.held.begin(), res.held.end(), false));
  if (const std::string warning = chi2_warning(res.chi2, res.degrees_of_freedom); !warning.empty()) res.warnings.push_back(warning);
}

// The covariance of the free coefficients at the fit (held ones come out zero), in display units:
// whitened_information_inverse (calibration/least_squares_covariance.h) of the whitened Jacobian, the
// robust loss applied as ceres::Covariance takes it.
void covariance_at_the_fit(Problem& P, const Eigen::VectorXd& scale, const std::string& plan_name, CalibrationResult& res) {
  std::vector<int> free;
  for (int i = 0; i < kCoefficientCount; ++i)
    if (!res.held[std::size_t(i)]) free.push_back(i);
  const std::optional<Eigen::MatrixXd> C = whitened_information_inverse(free_columns(dense_jacobian(P, res.held), free));
  if (!C) {
    // Readings far from any fit can drive the solve where the information is singular, though the
    // plan observes every coefficient: that is bad readings (exit 2), not the plan's geometry.
    if (!res.warnings.empty())
      throw InputError("readings", "the covariance at the fit could not be computed (its information matrix is singular) and " +
                                       res.warnings.front() + "; allowed: readings of this plan and instrument");
    throw GeometryError("the covariance of the plan \"" + excerpt(plan_name) + "\" could not be computed: its information matrix is singular");
  }
  res.covariance = Eigen::MatrixXd::Zero(kCoefficientCount, kCoefficientCount);
  for (std::size_t a = 0; a < free.size(); ++a)
    for (std::size_t b = 0; b < free.size(); ++b) res.covariance(free[a], free[b]) = (*C)(Eigen::Index(a), Eigen::Index(b));
  res.covariance = scale.asDiagonal() * res.covariance * scale.asDiagonal();  // back to display units
  res.one_sigma = res.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
}

}  // namespace

namespace solver {

CalibrationResult calibrate(const CalibrationReadings& rd, const SolveOptions& opt) {
  const Whitening w = whitening(rd, opt.quantization);
  CalibrationResult res;
  hold_what_the_plan_does_not_estimate(rd.plan, res);
  Start s = equilibrated_start(rd, w, opt.robust);
  Problem P = observable_problem(rd, w, s, opt, res);  // the problem of the last (observable) attempt
  gauss_newton_start(P, res.held, s.x, s.J_start);
  solve_with_ceres(P, opt, rd.plan.name, res);
  res.estimate = s.x.cwiseProduct(s.scale);
  residuals_at_the_fit(P, w, res);
  covariance_at_the_fit(P, s.scale, rd.plan.name, res);
  return res;
}

}  // namespace solver
}  // namespace isu
