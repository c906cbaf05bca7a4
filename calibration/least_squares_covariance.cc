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
                          " moves no residual: the log cannot determine it; allowed: positions that excite it, or a prior (--spec) to hold it at");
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
                        " direction(s) of the scaled information are zero); allowed: a log with more, and more varied, positions, or a prior "
                        "(--spec) to hold them at");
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

LeastSquaresCovariance least_squares_covariance_holding(const Eigen::MatrixXd& J, const Eigen::VectorXd& r, const Eigen::MatrixXd& Sigma,
                                                        SigmaFrom from, const std::vector<std::string>& names, const std::string& what,
                                                        const std::vector<bool>& held, const Eigen::VectorXd& held_variance) {
  const Eigen::Index p = J.cols();
  std::vector<Eigen::Index> free, fixed;
  for (Eigen::Index i = 0; i < p; ++i) (held.size() == std::size_t(p) && held[std::size_t(i)] ? fixed : free).push_back(i);
  if (fixed.empty()) {
    LeastSquaresCovariance c = least_squares_covariance(J, r, Sigma, from, names, what);
    c.held.assign(std::size_t(p), false);
    return c;
  }
  if (free.empty()) throw GeometryError("the " + what + " fit has every parameter held at its prior: the log determines none of them");
  Eigen::MatrixXd Jf(J.rows(), Eigen::Index(free.size())), Jh(J.rows(), Eigen::Index(fixed.size()));
  std::vector<std::string> free_names;
  for (std::size_t k = 0; k < free.size(); ++k) {
    Jf.col(Eigen::Index(k)) = J.col(free[k]);
    free_names.push_back(names[std::size_t(free[k])]);
  }
  Eigen::VectorXd Vh(Eigen::Index(fixed.size()));
  for (std::size_t k = 0; k < fixed.size(); ++k) {
    Jh.col(Eigen::Index(k)) = J.col(fixed[k]);
    Vh[Eigen::Index(k)] = held_variance[fixed[k]];
  }
  const LeastSquaresCovariance f = least_squares_covariance(Jf, r, Sigma, from, free_names, what);
  // What the held values' errors move the free estimates by: dp_f = -A_f J_h e_h.
  const Eigen::MatrixXd M = f.response * Jh;  // p_f x p_h
  const Eigen::MatrixXd consider = M * Vh.asDiagonal() * M.transpose();
  const Eigen::MatrixXd cross = -M * Vh.asDiagonal();
  LeastSquaresCovariance c = f;
  const auto expand = [&](const Eigen::MatrixXd& Cf) {
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(p, p);
    for (std::size_t a = 0; a < free.size(); ++a) {
      for (std::size_t b = 0; b < free.size(); ++b)
        C(free[a], free[b]) = Cf(Eigen::Index(a), Eigen::Index(b)) + consider(Eigen::Index(a), Eigen::Index(b));
      for (std::size_t b = 0; b < fixed.size(); ++b) C(free[a], fixed[b]) = C(fixed[b], free[a]) = cross(Eigen::Index(a), Eigen::Index(b));
    }
    for (std::size_t b = 0; b < fixed.size(); ++b) C(fixed[b], fixed[b]) = Vh[Eigen::Index(b)];
    return C;
  };
  c.prior = expand(f.prior);
  c.fit = expand(f.fit);
  c.used = expand(f.used);
  c.response = Eigen::MatrixXd::Zero(p, J.rows());
  c.weakest_direction = Eigen::VectorXd::Zero(p);
  c.column_scale = J.colwise().norm().transpose();
  for (std::size_t a = 0; a < free.size(); ++a) {
    c.response.row(free[a]) = f.response.row(Eigen::Index(a));
    c.weakest_direction[free[a]] = f.weakest_direction[Eigen::Index(a)];
  }
  c.held = held;
  return c;
}

std::vector<int> undetermined_parameters(const Eigen::MatrixXd& J, const std::vector<bool>& held) {
  std::vector<int> free, out;
  for (Eigen::Index i = 0; i < J.cols(); ++i)
    if (!(held.size() == std::size_t(J.cols()) && held[std::size_t(i)])) free.push_back(int(i));
  if (free.empty()) return out;
  Eigen::MatrixXd Js(J.rows(), Eigen::Index(free.size()));
  for (std::size_t k = 0; k < free.size(); ++k) {
    const double norm = J.col(free[k]).norm();
    if (!(norm > 0.0)) {
      out.push_back(free[k]);
      Js.col(Eigen::Index(k)).setZero();
    } else {
      Js.col(Eigen::Index(k)) = J.col(free[k]) / norm;
    }
  }
  if (!out.empty()) return out;
  if (J.rows() < Js.cols()) return free;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Js, Eigen::ComputeThinV);
  const Eigen::VectorXd& sv = svd.singularValues();
  // Each parameter's largest weight in a null direction; the heaviest first.
  std::vector<std::pair<double, int>> weight;
  for (Eigen::Index i = 0; i < Js.cols(); ++i) {
    double w = 0.0;
    for (Eigen::Index k = 0; k < sv.size(); ++k)
      if (!(sv[k] > 1e-10 * sv[0])) w = std::max(w, std::abs(svd.matrixV()(i, k)));
    if (w >= 0.3) weight.push_back({w, free[std::size_t(i)]});
  }
  std::stable_sort(weight.begin(), weight.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [w, i] : weight) out.push_back(i);
  return out;
}

std::vector<WeakParameter> weakly_determined(const LeastSquaresCovariance& c, const Eigen::VectorXd& scale, double fraction,
                                             double weak_ratio) {
  std::vector<WeakParameter> out;
  const Eigen::Index p = c.used.rows();
  // The free parameters' singular values (fewer than p when some are held).
  const double smin = c.singular_values[c.singular_values.size() - 1], smax = c.singular_values[0];
  for (Eigen::Index i = 0; i < p; ++i) {
    if (c.held.size() == std::size_t(p) && c.held[std::size_t(i)]) continue;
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
