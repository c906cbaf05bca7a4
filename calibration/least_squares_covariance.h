#pragma once
/// \file
/// The covariance of a least-squares estimate, formed so that it means what it says on any data
/// (docs/lab-data.md, "The one-sigmas"): in scaled coordinates, with two scales of the noise.
///
/// The fit minimised |r(p)|^2 without weights; at its solution J = dr/dp (n x p) and the residuals r.
/// Columns are equilibrated first, J_s = J D^-1 with D = diag(|J_i|), so that a parameter in counts
/// and one in rad carry the same weight in the rank decision (unscaled, a bias column of 6e-4 m/s^2
/// per count beside a scale column of 1.6e4 counts looks rank-deficient and its weakest directions get
/// no uncertainty). With J_s = U S V^T:
///   a priori:     C_prior = D^-1 V S^-1 U^T Sigma U S^-1 V^T D^-1, Sigma the residuals' own noise
///                 (from each interval's scatter): the sandwich of an unweighted fit;
///   a posteriori: C_fit = (J^T J)^-1 SSR / (n - p), the fit's own scatter;
///   the larger:   C_prior max(1, rho), rho = r^T Sigma^-1 r / E[r^T Sigma^-1 r] (the fit's reduced
///                 chi^2 against the prior noise; E = tr(Sigma^-1 (I - H) Sigma (I - H)), H the hat
///                 matrix), so that residuals scattering more than the prior explains widen it.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace isu {

/// Which scale of the noise a covariance takes: the prior's, the fit's, or the larger.
enum class SigmaFrom { kPrior, kFit, kLarger };

/// "prior", "fit", "larger".
const char* sigma_from_name(SigmaFrom s);

/// A least-squares estimate's covariance in its two scales, and the diagnostics behind it.
struct LeastSquaresCovariance {
  ///@{
  /// C_prior, C_fit and the one used (p x p, the parameters' units).
  Eigen::MatrixXd prior, fit, used;
  ///@}
  Eigen::MatrixXd response;           ///< A = D^-1 V S^-1 U^T (p x n): the estimate's error is -A times the residuals' noise
  SigmaFrom used_from = SigmaFrom::kLarger;  ///< Which the used covariance is.
  std::string used_rule;              ///< which one the used covariance is, and why, in words
  Eigen::VectorXd column_scale;       ///< D
  Eigen::VectorXd singular_values;    ///< of J_s, largest first
  Eigen::VectorXd weakest_direction;  ///< V's last column (scaled coordinates, unit length)
  int rank = 0;                       ///< of J_s at a relative threshold of 1e-10
  ///@{
  /// n and p.
  int residuals = 0, parameters = 0;
  ///@}
  double ssr = 0.0;                   ///< r^T r
  double fit_variance = 0.0;          ///< SSR / (n - p)
  double chi2_prior = 0.0;            ///< r^T Sigma^-1 r
  double chi2_expected = 0.0;         ///< E[r^T Sigma^-1 r] under the prior noise
  double fit_to_prior = 0.0;          ///< rho
  bool can_judge_itself = true;       ///< n - p >= 5
  /// The parameters held at a prior (least_squares_covariance_holding): fixed in the fit, their
  /// variance the prior's, and what their error moves the free ones by in the free ones' covariance.
  std::vector<bool> held;
};

/// Throws GeometryError when J_s is rank-deficient, naming `names` of the parameters that dominate
/// the null directions (`what` names the fit). Sigma must be symmetric positive semi-definite, n x n.
LeastSquaresCovariance least_squares_covariance(const Eigen::MatrixXd& J, const Eigen::VectorXd& r, const Eigen::MatrixXd& Sigma,
                                                SigmaFrom from, const std::vector<std::string>& names, const std::string& what);

/// The same with the parameters `held` fixed at a prior of variance `held_variance` (p each; zero
/// where free): the free parameters' covariance from their own columns J_f, plus the held ones' error
/// carried through the fit (the estimate moves by -A_f J_h e_h for an error e_h of the held values):
///   C_ff = C_f + A_f J_h V_h J_h^T A_f^T,  C_fh = -A_f J_h V_h,  C_hh = V_h.
/// n and p count the free parameters; `response` has zero rows, `weakest_direction` zeros, for the held.
LeastSquaresCovariance least_squares_covariance_holding(const Eigen::MatrixXd& J, const Eigen::VectorXd& r, const Eigen::MatrixXd& Sigma,
                                                        SigmaFrom from, const std::vector<std::string>& names, const std::string& what,
                                                        const std::vector<bool>& held, const Eigen::VectorXd& held_variance);

/// The free parameters (not `held`) that the data cannot determine: those whose column is zero, and
/// those of weight at least 0.3 in a null direction of the free columns' scaled Jacobian (singular
/// value at most 1e-10 of the largest), the heaviest first. Empty when the free parameters are all determined.
std::vector<int> undetermined_parameters(const Eigen::MatrixXd& J, const std::vector<bool>& held);

/// (J^T J)^-1 of a whitened Jacobian J (n x p, n >= p), from its column-pivoted QR, J P = Q R:
/// (J^T J)^-1 = P R^-1 R^-T P^T. Singular as ceres::Covariance's DENSE_SVD decides it
/// (min_reciprocal_condition_number 1e-14 on J^T J: a ratio of R's extreme diagonal below 1e-7):
/// nullopt then, and for n < p. J's columns should be equilibrated (the calibration solve's unknowns are
/// scaled by the Jacobian's column norms at the start): raw columns 1e8 apart are judged singular. The
/// weighted calibration solve's covariance (solver/ceres_calibrate.cc); J is factored in place.
std::optional<Eigen::MatrixXd> whitened_information_inverse(Eigen::MatrixXd J);

/// The parameters the data leave weakly determined: one-sigma above `fraction` of the parameter's
/// physical scale (`scale`, e.g. 1 rad, |s|, one g in raw units), or a weight of at least 0.5 in the
/// weakest direction of the scaled information when that direction's singular value is below
/// `weak_ratio` times the largest. Each with the reason in words.
struct WeakParameter {
  int index = 0;  ///< The parameter's index.
  ///@{
  /// one_sigma / scale
  double one_sigma = 0.0, relative = 0.0;
  ///@}
  std::string reason;  ///< Why it is weak, in words.
};
/// The weakly determined parameters of `c`, each with its reason (none of those `c` holds).
std::vector<WeakParameter> weakly_determined(const LeastSquaresCovariance& c, const Eigen::VectorXd& scale, double fraction,
                                             double weak_ratio);

/// Which of the candidate observations (each a block of rows H, k x p, in the parameters' units, each
/// row with independent noise of variance `noise_variance`) reduces sum_i var_i / var_i(now) over
/// `targets` the most (C - C H^T (H C H^T + s^2 I)^-1 H C): the index, and the targets' one-sigmas after.
struct BestObservation {
  int index = -1;  ///< The best candidate (-1 when none).
  Eigen::VectorXd one_sigma_after;  ///< The targets' one-sigmas after adding it.
};
/// The candidate that best reduces the targets' variances.
BestObservation best_added_observation(const Eigen::MatrixXd& C, const std::vector<Eigen::MatrixXd>& candidates, double noise_variance,
                                       const std::vector<int>& targets);

}  // namespace isu
