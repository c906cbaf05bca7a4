#include "calibration/rotation_preintegration.h"

#include <cmath>

#include <Eigen/Geometry>

#include "models/earth.h"

namespace isu {

using Vec3 = Eigen::Vector3d;

Eigen::Matrix3d skew3(const Vec3& v) { return cross_matrix(v); }

Eigen::Matrix3d so3_exp(const Vec3& phi) {
  const double t2 = phi.squaredNorm();
  const Eigen::Matrix3d K = skew3(phi);
  double a, b;  // sin t / t, (1 - cos t) / t^2
  if (t2 < 1e-8) {
    a = 1.0 - t2 / 6.0;
    b = 0.5 - t2 / 24.0;
  } else {
    const double t = std::sqrt(t2);
    a = std::sin(t) / t;
    b = (1.0 - std::cos(t)) / t2;
  }
  return Eigen::Matrix3d::Identity() + a * K + b * K * K;
}

Vec3 so3_log(const Eigen::Matrix3d& R) {
  const double c = std::max(-1.0, std::min(1.0, 0.5 * (R.trace() - 1.0)));
  const double t = std::acos(c);
  const Vec3 v(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  if (t < 1e-6) return 0.5 * v;
  if (t > 3.14159265358979323846 - 1e-6) {
    // Near a half turn: the axis from the symmetric part.
    const Eigen::Matrix3d S = 0.5 * (R + Eigen::Matrix3d::Identity());
    int k = 0;
    S.diagonal().maxCoeff(&k);
    Vec3 axis = S.col(k) / std::sqrt(std::max(S(k, k), 1e-300));
    if (axis.dot(v) < 0) axis = -axis;
    return t * axis.normalized();
  }
  return t / (2.0 * std::sin(t)) * v;
}

Eigen::Matrix3d so3_right_jacobian(const Vec3& phi) {
  const double t2 = phi.squaredNorm();
  const Eigen::Matrix3d K = skew3(phi);
  double a, b;  // (1 - cos t) / t^2, (t - sin t) / t^3
  if (t2 < 1e-8) {
    a = 0.5 - t2 / 24.0;
    b = 1.0 / 6.0 - t2 / 120.0;
  } else {
    const double t = std::sqrt(t2);
    a = (1.0 - std::cos(t)) / t2;
    b = (t - std::sin(t)) / (t2 * t);
  }
  return Eigen::Matrix3d::Identity() - a * K + b * K * K;
}

Eigen::Matrix3d gyro_triad_matrix(const double* p) {
  Eigen::Matrix3d T;
  T << 1, -p[0], p[1], p[2], 1, -p[3], -p[4], p[5], 1;
  return T * Vec3(p[6], p[7], p[8]).asDiagonal();
}

namespace {

// Exp(phi) and J_r(phi) from one sine and cosine.
void exp_and_right_jacobian(const Vec3& phi, Eigen::Matrix3d& R, Eigen::Matrix3d& Jr) {
  const double t2 = phi.squaredNorm();
  const Eigen::Matrix3d K = skew3(phi), K2 = K * K;
  double a, b, c;  // sin t / t, (1 - cos t) / t^2, (t - sin t) / t^3
  if (t2 < 1e-8) {
    a = 1.0 - t2 / 6.0;
    b = 0.5 - t2 / 24.0;
    c = 1.0 / 6.0 - t2 / 120.0;
  } else {
    const double t = std::sqrt(t2), st = std::sin(t), ct = std::cos(t);
    a = st / t;
    b = (1.0 - ct) / t2;
    c = (t - st) / (t2 * t);
  }
  R = Eigen::Matrix3d::Identity() + a * K + b * K2;
  Jr = Eigen::Matrix3d::Identity() - b * K + c * K2;
}

// d w / d p for w = T_g K_g v (v = raw - bias), 3 x 9.
Eigen::Matrix<double, 3, 9> rate_jacobian(const double* p, const Vec3& v) {
  const double x = p[6] * v[0], y = p[7] * v[1], z = p[8] * v[2];
  Eigen::Matrix<double, 3, 9> J = Eigen::Matrix<double, 3, 9>::Zero();
  J(0, 0) = -y;
  J(0, 1) = z;
  J(1, 2) = x;
  J(1, 3) = -z;
  J(2, 4) = -x;
  J(2, 5) = y;
  J.col(6) = v[0] * Vec3(1.0, p[2], -p[4]);
  J.col(7) = v[1] * Vec3(-p[0], 1.0, p[5]);
  J.col(8) = v[2] * Vec3(p[1], -p[3], 1.0);
  return J;
}

}  // namespace

PreintegratedRotation preintegrate_rotation(const double* p, const ImuLog& log, std::size_t b, std::size_t e, const Vec3& bias,
                                            bool jacobians) {
  PreintegratedRotation out;
  if (b == e) return out;
  const Eigen::Matrix3d M = gyro_triad_matrix(p);
  const std::ptrdiff_t step = e > b ? 1 : -1;
  const std::size_t n = std::size_t(std::abs(std::ptrdiff_t(e) - std::ptrdiff_t(b)));
  // Step s runs from sample b + s step to b + (s + 1) step; walked from the last step back to the
  // first, so that C (the product of the steps after s) is at hand when step s is added.
  Eigen::Matrix3d C = Eigen::Matrix3d::Identity();
  const auto sample = [&](std::size_t s) { return std::size_t(std::ptrdiff_t(b) + std::ptrdiff_t(s) * step); };
  Vec3 v1 = log.gyro.row(Eigen::Index(sample(n))).transpose() - bias;
  Vec3 w1 = M * v1;
  Eigen::Matrix<double, 3, 9> dw1 = jacobians ? rate_jacobian(p, v1) : Eigen::Matrix<double, 3, 9>::Zero();
  for (std::size_t s = n; s-- > 0;) {
    const std::size_t i0 = sample(s), i1 = sample(s + 1);
    const Vec3 v0 = log.gyro.row(Eigen::Index(i0)).transpose() - bias;
    const Vec3 w0 = M * v0;
    const double h = log.t_s[i1] - log.t_s[i0];
    const Vec3 phi = 0.5 * h * (w0 + w1) + (h * h / 12.0) * w0.cross(w1);
    if (jacobians) {
      // Each sample's rate Jacobian serves the two steps that meet at it.
      Eigen::Matrix3d E, Jr;
      exp_and_right_jacobian(phi, E, Jr);
      const Eigen::Matrix<double, 3, 9> dw0 = rate_jacobian(p, v0);
      const Eigen::Matrix3d A = C.transpose() * Jr * (0.5 * h);
      out.d_params.noalias() += A * (dw0 + dw1);
      out.d_bias.noalias() -= A * (2.0 * M);
      dw1 = dw0;
      C = E * C;
    } else {
      C = so3_exp(phi) * C;
    }
    v1 = v0;
    w1 = w0;
  }
  out.R = C;
  return out;
}

}  // namespace isu
