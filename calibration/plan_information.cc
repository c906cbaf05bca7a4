// One of the translation units that differentiate: ceres::Jet for the readings' Jacobian.
#include "calibration/plan_information.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include <Eigen/Eigenvalues>
#include <ceres/jet.h>

#include "calibration/calibration_model.h"
#include "calibration/calibration_simulation.h"
#include "models/input_error.h"

namespace isu {

ReadingJacobian position_jacobian(const CalibrationPlan& plan, const PlanPosition& p, const InstrumentSpec& inst,
                                  const CaltimeSpectra* noise, bool quantization, NoiseSigmaMemo* memo) {
  // The data time the counters span: whole clock counts, as the readings generator has it.
  const double dt = std::round(p.data_time_s * plan.clock_hz) / plan.clock_hz;
  const PositionEnvironment env = position_environment(plan, p);
  const ReadingSigmas sigma = reading_sigmas(plan, p, inst, noise, quantization, dt, memo);
  ReadingJacobian J = ReadingJacobian::Zero();
  // One reading's row: its instrument's N terms as Jets at the nominal, each seeded with the SI
  // value of one display unit, through `predict`.
  auto row = [&](auto seed_tag, int reading, int first, const auto& terms, double reading_sigma, const auto& predict) {
    constexpr int N = decltype(seed_tag)::value;
    using Jet = ceres::Jet<double, N>;
    Eigen::Matrix<Jet, N, 1> c;
    for (int t = 0; t < N; ++t) {
      c[t] = Jet(inst.nominal[first + t]);
      c[t].v[t] = terms[std::size_t(t)].display_unit_si;
    }
    const Jet count = predict(c);
    for (int t = 0; t < N; ++t) J(reading, first + t) = count.v[t] / reading_sigma;
  };
  for (int k = 0; k < 3; ++k) {
    row(std::integral_constant<int, kGyroTermCount>{}, k, gyro_index(k, 0), gyro_terms(), sigma.gyro[std::size_t(k)],
        [&](const auto& c) { return predicted_gyro_pulses(env, inst, k, c, dt); });
    row(std::integral_constant<int, kAccelTermCount>{}, 3 + k, accel_index(k, 0), accel_terms(), sigma.accel[std::size_t(k)],
        [&](const auto& c) { return predicted_accel_difference(env, inst, k, c, dt); });
  }
  return J;
}

std::vector<bool> estimated_coefficients(const CalibrationPlan& plan) {
  std::vector<bool> out(kCoefficientCount, false);
  auto in = [](const std::vector<std::string>& groups, const char* group) {
    return groups.empty() || std::find(groups.begin(), groups.end(), group) != groups.end();
  };
  for (int k = 0; k < 3; ++k) {
    for (int t = 0; t < kGyroTermCount; ++t) out[std::size_t(gyro_index(k, t))] = in(plan.estimate_gyro, gyro_terms()[std::size_t(t)].group);
    for (int t = 0; t < kAccelTermCount; ++t)
      out[std::size_t(accel_index(k, t))] = in(plan.estimate_accelerometer, accel_terms()[std::size_t(t)].group);
  }
  return out;
}

std::vector<int> unobserved_coefficients(const Eigen::MatrixXd& M, const std::vector<bool>& estimated) {
  std::vector<int> free, out;
  for (int i = 0; i < kCoefficientCount; ++i)
    if (estimated[std::size_t(i)]) free.push_back(i);
  const int n = int(free.size());
  Eigen::MatrixXd A(n, n);
  Eigen::VectorXd d(n);
  for (int r = 0; r < n; ++r) d[r] = std::sqrt(M(free[std::size_t(r)], free[std::size_t(r)]));
  for (int r = 0; r < n; ++r) {
    if (d[r] == 0.0) out.push_back(free[std::size_t(r)]);
    for (int c = 0; c < n; ++c)
      A(r, c) = d[r] > 0 && d[c] > 0 ? M(free[std::size_t(r)], free[std::size_t(c)]) / (d[r] * d[c]) : (r == c ? 1.0 : 0.0);
  }
  if (!out.empty()) return out;
  // The correlation form of the information: an eigenvalue below 1e-14 of the largest is a null
  // direction (the column-scaled Jacobian's singular value below 1e-7 of its largest: the solve's test).
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A);
  const double top = es.eigenvalues().maxCoeff();
  Eigen::VectorXd share = Eigen::VectorXd::Zero(n);
  for (int e = 0; e < n; ++e)
    if (es.eigenvalues()[e] <= 1e-14 * top) share += es.eigenvectors().col(e).cwiseAbs2();
  for (int r = 0; r < n; ++r)
    if (share[r] > 0.1) out.push_back(free[std::size_t(r)]);
  return out;
}

Eigen::MatrixXd predicted_covariance(const CalibrationPlan& plan, const InstrumentSpec& inst, const CaltimeSpectra* noise,
                                     bool quantization, std::vector<int>* held_unobservable) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(kCoefficientCount, kCoefficientCount);
  NoiseSigmaMemo memo;
  for (const auto& p : plan.positions) {
    const ReadingJacobian J = position_jacobian(plan, p, inst, noise, quantization, &memo);
    M.noalias() += J.transpose() * J;
  }
  std::vector<bool> est = estimated_coefficients(plan);
  const std::vector<int> bad = unobserved_coefficients(M, est);
  if (!bad.empty() && held_unobservable) {
    // Held at their nominal values, as calibrate --hold-unobservable holds them.
    *held_unobservable = bad;
    for (const int i : bad) est[std::size_t(i)] = false;
  } else if (!bad.empty()) {
    std::string names;
    for (const int i : bad) names += (names.empty() ? "" : ", ") + coefficient_name(i);
    throw GeometryError("the plan \"" + plan.name + "\" does not observe " + names +
                                        "; allowed: a plan whose positions observe every coefficient it estimates");
  }
  std::vector<int> free;
  for (int i = 0; i < kCoefficientCount; ++i)
    if (est[std::size_t(i)]) free.push_back(i);
  const int n = int(free.size());
  Eigen::MatrixXd Mf(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) Mf(r, c) = M(free[std::size_t(r)], free[std::size_t(c)]);
  // Equilibrated before inverting: the terms' information differs by many orders of magnitude.
  const Eigen::VectorXd s = Mf.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd A = s.asDiagonal() * Mf * s.asDiagonal();
  const Eigen::MatrixXd Ainv = A.ldlt().solve(Eigen::MatrixXd::Identity(n, n));
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(kCoefficientCount, kCoefficientCount);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) C(free[std::size_t(r)], free[std::size_t(c)]) = s[r] * Ainv(r, c) * s[c];
  return C;
}

}  // namespace isu
