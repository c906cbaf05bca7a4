#include "calibration/gyro_direction_fit.h"

#include <cmath>

#include <Eigen/Cholesky>

namespace isu {

using Vec3 = Eigen::Vector3d;

Vec3 direction_residual(const DirectionMotion& m, const PreintegratedRotation& r) { return m.u_after - r.R.transpose() * m.u_before; }

Eigen::Matrix<double, 3, 9> direction_jacobian(const DirectionMotion& m, const PreintegratedRotation& r) {
  // R(p + dp) = R Exp(H dp): R^T u moves by (R^T u) x (H dp), so the residual by -[R^T u]x H dp.
  return -skew3(r.R.transpose() * m.u_before) * r.d_params;
}

Eigen::Matrix3d direction_bias_jacobian(const DirectionMotion& m, const PreintegratedRotation& r) {
  return -skew3(r.R.transpose() * m.u_before) * r.d_bias;
}

namespace {

std::vector<PreintegratedRotation> pass(const ImuLog& log, const std::vector<DirectionMotion>& motions, const Vec3& bias, const double* p,
                                        bool jacobians) {
  std::vector<PreintegratedRotation> out;
  out.reserve(motions.size());
  for (const auto& m : motions) out.push_back(preintegrate_rotation(p, log, m.b, m.e, bias, jacobians));
  return out;
}

double ssr_of(const std::vector<DirectionMotion>& motions, const std::vector<PreintegratedRotation>& rot) {
  double s = 0.0;
  for (std::size_t k = 0; k < motions.size(); ++k) s += direction_residual(motions[k], rot[k]).squaredNorm();
  return s;
}

// The model of a pass: each motion's rotation R_k Exp(H_k d) for a change d of the parameters.
double model_ssr(const std::vector<DirectionMotion>& motions, const std::vector<PreintegratedRotation>& rot, const Eigen::Matrix<double, 9, 1>& d) {
  double s = 0.0;
  for (std::size_t k = 0; k < motions.size(); ++k) {
    const Eigen::Matrix3d R = rot[k].R * so3_exp(rot[k].d_params * d);
    s += (motions[k].u_after - R.transpose() * motions[k].u_before).squaredNorm();
  }
  return s;
}

}  // namespace

double direction_ssr(const ImuLog& log, const std::vector<DirectionMotion>& motions, const Vec3& bias, const std::array<double, 9>& p) {
  return ssr_of(motions, pass(log, motions, bias, p.data(), false));
}

void hold_in_normal_equations(Eigen::Matrix<double, 9, 9>& A, Eigen::Matrix<double, 9, 1>& g, const std::array<bool, 9>& held) {
  for (int i = 0; i < 9; ++i) {
    if (!held[std::size_t(i)]) continue;
    A.row(i).setZero();
    A.col(i).setZero();
    A(i, i) = 1.0;
    g[i] = 0.0;
  }
}

GyroDirectionFit fit_gyro_directions(const ImuLog& log, const std::vector<DirectionMotion>& motions, const Vec3& bias,
                                     const std::array<double, 9>& start, int max_iterations, const std::array<bool, 9>& held) {
  using Vec9 = Eigen::Matrix<double, 9, 1>;
  using Mat9 = Eigen::Matrix<double, 9, 9>;
  GyroDirectionFit f;
  f.p = start;
  f.rotations = pass(log, motions, bias, f.p.data(), true);
  f.passes = 1;
  f.ssr = ssr_of(motions, f.rotations);
  for (int outer = 0; outer < 50 && f.iterations < max_iterations; ++outer) {
    // Levenberg-Marquardt on the pass's model.
    Vec9 d = Vec9::Zero();
    double cost = f.ssr, lambda = 1e-4;
    bool moved = false;
    for (int it = 0; it < 100 && f.iterations < max_iterations; ++it) {
      ++f.iterations;
      Mat9 JtJ = Mat9::Zero();
      Vec9 Jtr = Vec9::Zero();
      for (std::size_t k = 0; k < motions.size(); ++k) {
        PreintegratedRotation at = f.rotations[k];
        at.R = f.rotations[k].R * so3_exp(f.rotations[k].d_params * d);
        const Eigen::Matrix<double, 3, 9> J = direction_jacobian(motions[k], at);
        const Vec3 r = direction_residual(motions[k], at);
        JtJ.noalias() += J.transpose() * J;
        Jtr.noalias() += J.transpose() * r;
      }
      Mat9 A = JtJ;
      A.diagonal() += lambda * JtJ.diagonal().cwiseMax(1e-300);
      hold_in_normal_equations(A, Jtr, held);
      const Vec9 step = -A.ldlt().solve(Jtr);
      const double trial = model_ssr(motions, f.rotations, d + step);
      const double predicted = -step.dot(Jtr);  // the linear model's decrease (half of it, to first order)
      if (trial < cost) {
        d += step;
        moved = true;
        const double gain = cost - trial;
        cost = trial;
        lambda = std::max(1e-12, lambda / 10.0);
        if (gain <= 1e-15 * cost + 1e-300 || std::abs(predicted) <= 1e-15 * cost) break;
      } else {
        lambda *= 10.0;
        if (lambda > 1e12) break;
      }
    }
    // Nothing the model can still gain beyond round-off: the last pass's parameters stand.
    if (!moved || f.ssr - cost <= 1e-12 * f.ssr) break;
    // A new pass from the moved parameters; halve the move while the true cost does not fall.
    std::array<double, 9> p = f.p;
    std::vector<PreintegratedRotation> rot;
    double ssr = 0.0;
    bool accepted = false;
    for (int half = 0; half < 4; ++half) {
      for (int i = 0; i < 9; ++i) p[std::size_t(i)] = f.p[std::size_t(i)] + d[i];
      rot = pass(log, motions, bias, p.data(), true);
      ++f.passes;
      ssr = ssr_of(motions, rot);
      if (ssr <= f.ssr) {
        accepted = true;
        break;
      }
      d *= 0.5;
    }
    if (!accepted) break;
    const double gain = f.ssr - ssr;
    f.p = p;
    f.rotations = std::move(rot);
    f.ssr = ssr;
    if (gain <= 1e-12 * ssr + 1e-300) break;
  }
  return f;
}

}  // namespace isu
