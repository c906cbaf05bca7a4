// The evaluation of a design against its targets (plan_design_parts.h): each target's ratio of
// its variance to its target's, the conditioning, and the gradient the relaxation and rounding follow.
#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "calibration/plan_design_parts.h"

namespace isu::design {

bool Evaluation::well_conditioned() const { return std::all_of(conditioned.begin(), conditioned.end(), [](bool c) { return c; }); }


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
                    double min_conditioning, bool weakest) {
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


}  // namespace isu::design
