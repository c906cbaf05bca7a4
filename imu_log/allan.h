#pragma once
/// \file
/// The overlapping Allan deviation of a rate channel from data (IEEE Std 952, Annex C; Riley, NIST
/// Special Publication 1065), at octave-spaced tau = m tau0, m = 1, 2, 4, ..., from the cumulative sum
/// theta of the (mean-removed) samples: O(N) per tau,
///   sigma^2(m tau0) = sum_k (theta_{k+2m} - 2 theta_{k+m} + theta_k)^2 / (2 (m tau0)^2 (N + 1 - 2m)),
/// with its confidence interval from the chi-square law of edf equivalent degrees of freedom: the
/// noise type identified at each tau and Greenhall's edf for it (imu_log/allan_edf.h; the other
/// deviations: imu_log/allan_deviations.h). And the fit of the IEEE Std 952 terms to the Allan variance,
///   sigma^2(tau) = 3 Q^2 / tau^2 + N^2 / tau + (2 ln 2 / pi) B^2 + K^2 tau / 3 + R^2 tau^2 / 2,
/// linear in the squares, by weighted non-negative least squares (every subset of the five terms, the
/// best with all squares >= 0; weights edf / (2 sigma^4)), with the one-sigma of each coefficient.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "imu_log/allan_deviations.h"

namespace isu {

/// One point of an Allan-type deviation, with its confidence interval.
struct AllanPoint {
  std::size_t m = 0;  ///< tau / tau0.
  double tau_s = 0.0;  ///< The averaging time tau (s).
  double deviation = 0.0;       ///< in the channel's unit (a rate)
  ///@{
  /// the confidence interval of the deviation
  double low = 0.0, high = 0.0;
  ///@}
  double edf = 0.0;  ///< The equivalent degrees of freedom of the interval.
  int alpha = 0;              ///< the noise type identified at this tau (S_y ~ f^alpha)
  std::string noise_method;   ///< how: "lag-1 acf", "B1", "B1 and R(n)", "none"
};

/// `confidence` is the two-sided probability of the interval (0.683: one sigma).
std::vector<AllanPoint> overlapping_allan(const Eigen::VectorXd& rate, double tau0_s, double confidence = 0.683);
/// Any of the deviations at a tau set.
std::vector<AllanPoint> allan_deviation(const Eigen::VectorXd& rate, double tau0_s, Deviation deviation, TauSet taus,
                                        double confidence = 0.683);

/// The deviation at one m by the direct O(N m) sum of differences of overlapping averages: a reference.
double overlapping_allan_direct(const Eigen::VectorXd& rate, double tau0_s, std::size_t m);

/// One IEEE Std 952 term of the fit.
struct AllanTerm {
  const char* name;  ///< quantization, random_walk, bias_instability, rate_random_walk, rate_ramp
  ///@{
  /// Q (rate s), N (rate sqrt(s)), B (rate), K (rate / sqrt(s)), R (rate / s)
  double value = 0.0, one_sigma = 0.0;
  ///@}
  bool fitted = false;                  ///< in the chosen subset
  /// Whether the log resolves it: it makes at least half the fitted variance at some measured tau,
  /// and its one-sigma is below its value. Else `note` says where it would show and what log that needs.
  bool resolved = false;
  std::string note;  ///< Where an unresolved term would show, and what log that needs.
};

/// The fit of the IEEE Std 952 terms to an Allan variance.
struct AllanFit {
  std::vector<AllanTerm> terms;  ///< the five, in the order above
  double chi2 = 0.0;  ///< The weighted sum of squares at the fit.
  int dof = 0;  ///< Its degrees of freedom.
  /// The fitted Allan variance at `tau_s` (s).
  double fitted_variance(double tau_s) const;
};

/// Fits the five terms to `points` by weighted non-negative least squares (the best subset).
AllanFit fit_allan_terms(const std::vector<AllanPoint>& points);

}  // namespace isu
