#include "calibration/least_squares_covariance.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "models/input_error.h"
#include "models/units.h"

namespace isu {

const char* sigma_from_name(SigmaFrom s) {
  switch (s) {
    case SigmaFrom::kPrior: return "prior";
    case SigmaFrom::kFit: return "fit";
    case SigmaFrom::kLarger: return "larger";
  }
  return "larger";
}

LeastSquaresCovariance least_squares_covariance(const Eigen::MatrixXd& J, const Eigen::VectorXd& r, const Eigen::MatrixXd& Sigma,
                                                SigmaFrom from, const std::vector<std::string>& names, const std::string& what) {
  LeastSquaresCovariance c;
  const Eigen::Index n = J.rows(), p = J.cols();
  c.residuals = int(n);
  c.parameters = int(p);
  if (n <= p)
    throw GeometryError("the " + what + " fit has " + std::to_string(n) + " residuals for " + std::to_string(p) +
                        " parameters; allowed: more static intervals (turn the unit to more positions)");
  c.column_scale = J.colwise().norm().transpose();
  for (Eigen::Index i = 0; i < p; ++i)
    if (!(c.column_scale[i] > 0.0))
      throw GeometryError("the " + what + " parameter " + names[std::size_t(i)] +
                          " moves no residual: the log cannot determine it; allowed: positions that excite it");
  const Eigen::MatrixXd Js = J * c.column_scale.cwiseInverse().asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Js, Eigen::ComputeThinU | Eigen::ComputeThinV);
  c.singular_values = svd.singularValues();
  const Eigen::MatrixXd& V = svd.matrixV();
  c.weakest_direction = V.col(p - 1);
  const double smax = c.singular_values[0];
  c.rank = int((c.singular_values.array() > 1e-10 * smax).count());
  if (c.rank < p) {
    // Name what the null directions are made of.
    std::string named;
    for (Eigen::Index k = c.rank; k < p; ++k)
      for (Eigen::Index i = 0; i < p; ++i)
        if (std::abs(V(i, k)) >= 0.3 && named.find(names[std::size_t(i)]) == std::string::npos)
          named += (named.empty() ? "" : ", ") + names[std::size_t(i)];
    throw GeometryError("the " + what + " parameters " + named + " are not determined by this log (" + std::to_string(p - c.rank) +
                        " direction(s) of the scaled information are zero); allowed: a log with more, and more varied, positions");
  }
  const Eigen::MatrixXd& U = svd.matrixU();
  const Eigen::VectorXd sinv = c.singular_values.cwiseInverse();
  // A = D^-1 V S^-1 U^T: the estimate's linear response to the residuals (dp = -A dr).
  const Eigen::MatrixXd A = c.column_scale.cwiseInverse().asDiagonal() * V * sinv.asDiagonal() * U.transpose();
  c.prior = A * Sigma * A.transpose();
  c.response = A;
  const Eigen::MatrixXd info_inv = c.column_scale.cwiseInverse().asDiagonal() * V * sinv.cwiseAbs2().asDiagonal() * V.transpose() *
                                   c.column_scale.cwiseInverse().asDiagonal();
  c.ssr = r.squaredNorm();
  c.fit_variance = c.ssr / double(n - p);
  c.fit = info_inv * c.fit_variance;
  c.can_judge_itself = n - p >= 5;
  // rho: r^T Sigma^+ r against its expectation under the prior noise, through Sigma's eigenvectors
  // (a pseudo-inverse: directions of no prior noise carry no weight).
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (Sigma + Sigma.transpose()));
  const Eigen::VectorXd ev = es.eigenvalues();
  const double evmax = std::max(0.0, ev.maxCoeff());
  Eigen::VectorXd evinv = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i)
    if (ev[i] > 1e-12 * evmax) evinv[i] = 1.0 / ev[i];
  const Eigen::MatrixXd Sinv = es.eigenvectors() * evinv.asDiagonal() * es.eigenvectors().transpose();
  c.chi2_prior = r.dot(Sinv * r);
  const Eigen::MatrixXd I_H = Eigen::MatrixXd::Identity(n, n) - U * U.transpose();
  c.chi2_expected = (Sinv * I_H * Sigma * I_H).trace();
  c.fit_to_prior = c.chi2_expected > 0.0 ? c.chi2_prior / c.chi2_expected : 0.0;
  c.used_from = from;
  if (!(evmax > 0.0) && from != SigmaFrom::kPrior) {
    // Data without any noise of their own (a synthetic log): only the fit's scatter can say anything.
    c.used = c.fit;
    c.used_rule = std::string(sigma_from_name(from)) + ": the fit's own scatter (the intervals show no noise at all)";
    return c;
  }
  switch (from) {
    case SigmaFrom::kPrior:
      c.used = c.prior;
      c.used_rule = "prior: the noise of each interval's mean, from its own scatter (--sigma-from prior)";
      break;
    case SigmaFrom::kFit:
      c.used = c.fit;
      c.used_rule = "fit: (J^T J)^-1 SSR/(n - p), the fit's own scatter (--sigma-from fit)";
      break;
    case SigmaFrom::kLarger:
      if (c.fit_to_prior > 1.0) {
        c.used = c.prior * c.fit_to_prior;
        c.used_rule = "larger: the residuals scatter " + format_number(std::sqrt(c.fit_to_prior), 3) +
                      " times more than the intervals' own noise explains, so the prior covariance is widened by that";
      } else {
        c.used = c.prior;
        c.used_rule = "larger: the prior, from the intervals' own noise (the residuals scatter no more than it explains: " +
                      format_number(std::sqrt(c.fit_to_prior), 3) + " times)";
      }
      break;
  }
  if (!c.can_judge_itself)
    c.used_rule += "; with n - p = " + std::to_string(n - p) + " the fit cannot judge its own scatter";
  return c;
}

std::vector<WeakParameter> weakly_determined(const LeastSquaresCovariance& c, const Eigen::VectorXd& scale, double fraction,
                                             double weak_ratio) {
  std::vector<WeakParameter> out;
  const Eigen::Index p = c.used.rows();
  const double smin = c.singular_values[p - 1], smax = c.singular_values[0];
  for (Eigen::Index i = 0; i < p; ++i) {
    WeakParameter w;
    w.index = int(i);
    w.one_sigma = std::sqrt(std::max(0.0, c.used(i, i)));
    w.relative = scale[i] > 0.0 ? w.one_sigma / scale[i] : 0.0;
    if (w.relative > fraction)
      w.reason = "one-sigma " + format_number(w.one_sigma, 2) + " is " + format_number(w.relative, 2) + " of its scale " +
                 format_number(scale[i], 3) + " (above " + format_number(fraction) + ")";
    else if (smin < weak_ratio * smax && std::abs(c.weakest_direction[i]) >= 0.5)
      w.reason = "dominates the weakest direction of the information (singular value " + format_number(smin / smax, 2) +
                 " of the largest)";
    if (!w.reason.empty()) out.push_back(w);
  }
  return out;
}

BestObservation best_added_observation(const Eigen::MatrixXd& C, const std::vector<Eigen::MatrixXd>& candidates, double noise_variance,
                                       const std::vector<int>& targets) {
  BestObservation best;
  double best_score = 0.0;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const Eigen::MatrixXd& H = candidates[k];
    const Eigen::MatrixXd CHt = C * H.transpose();
    const Eigen::MatrixXd S = H * CHt + noise_variance * Eigen::MatrixXd::Identity(H.rows(), H.rows());
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
    if (ldlt.info() != Eigen::Success) continue;
    const Eigen::MatrixXd K = ldlt.solve(CHt.transpose());  // S^-1 H C
    double score = 0.0;
    Eigen::VectorXd after(Eigen::Index(targets.size()));
    for (std::size_t t = 0; t < targets.size(); ++t) {
      const int i = targets[t];
      const double reduced = CHt.row(i).dot(K.col(i));
      score += C(i, i) > 0.0 ? reduced / C(i, i) : 0.0;
      after[Eigen::Index(t)] = std::sqrt(std::max(0.0, C(i, i) - reduced));
    }
    if (score > best_score) {
      best_score = score;
      best.index = int(k);
      best.one_sigma_after = after;
    }
  }
  return best;
}

std::optional<Eigen::MatrixXd> whitened_information_inverse(Eigen::MatrixXd J) {
  const Eigen::Index n = J.cols();
  if (J.rows() < n) return std::nullopt;
  const Eigen::ColPivHouseholderQR<Eigen::Ref<Eigen::MatrixXd>> qr(J);  // in place
  const double r_max = n > 0 ? std::abs(qr.matrixR()(0, 0)) : 0.0;
  const double r_min = n > 0 ? std::abs(qr.matrixR()(n - 1, n - 1)) : 0.0;
  if (!(r_max > 0.0) || !(r_min > 1e-7 * r_max) || !std::isfinite(r_min / r_max)) return std::nullopt;
  const Eigen::MatrixXd R = qr.matrixR().topLeftCorner(n, n).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd R_inv = R.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(n, n));
  const Eigen::MatrixXd C_pivoted = R_inv * R_inv.transpose();
  const auto& perm = qr.colsPermutation().indices();  // column k of J P is column perm[k] of J
  Eigen::MatrixXd C(n, n);
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = 0; b < n; ++b) C(perm[a], perm[b]) = C_pivoted(a, b);
  return C;
}

}  // namespace isu
