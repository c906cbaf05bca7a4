#pragma once
/// \file
/// Van Loan's discretisation of a linear system with white process noise (C. F. Van Loan, "Computing
/// integrals involving the matrix exponential", IEEE Trans. Automatic Control 23, 1978): for
/// x' = F x + w, E[w(t) w(s)^T] = Qc delta(t - s), over a step dt with F constant,
///   exp([-F  Qc; 0  F^T] dt) = [.  Phi^-1 Qd; 0  Phi^T],
/// Phi = exp(F dt) the transition and Qd = integral_0^dt exp(F s) Qc exp(F s)^T ds the process noise.
/// Exact for piecewise-constant dynamics: no Taylor truncation.
#include <Eigen/Core>

namespace isu {

/// The transition and the process noise of one step.
struct DiscreteStep {
  Eigen::MatrixXd Phi;  ///< exp(F dt)
  Eigen::MatrixXd Qd;   ///< the process noise accumulated over the step (symmetric)
};

/// The step of `dt_s` (s) for dynamics `F` (n x n) and white-noise intensity `Qc` (n x n, symmetric).
DiscreteStep van_loan_step(const Eigen::MatrixXd& F, const Eigen::MatrixXd& Qc, double dt_s);

}  // namespace isu
