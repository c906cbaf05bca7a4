#pragma once
// The uncertainty of a deviation as stability laboratories compute it:
// - the noise type at each tau, by the lag-1 autocorrelation of the tau-averaged rate (Riley and
//   Greenhall, "Power law noise identification using the lag 1 autocorrelation", 2004; NIST SP 1065
//   section 5.6): differenced until rho = r1 / (1 + r1) < 0.25, alpha = -2 (rho + d) for rate
//   (frequency) data, white and flicker phase told apart by the R(n) ratio (modified over Allan
//   variance, from every sample); where fewer than 30 averages remain, R(n) tells phase from rate
//   noise and Barnes's B1 ratio (the standard variance of the averages over their Allan variance,
//   against its value for each power law) the rate noise's law;
// - the equivalent degrees of freedom of Greenhall and Riley ("Uncertainty of stability variances
//   based on finite differences", 2003/2004): the general algorithm for the Allan (d = 2) and
//   Hadamard (d = 3) variances, overlapping or not, unmodified or modified, for alpha = 2 .. -4 with
//   alpha + 2d > 1; the total deviation's edf from NIST SP 1065's Table 7;
// - the chi-square interval at a confidence (0.683 by default).
// alpha is the exponent of the rate's power spectral density, S_y(f) ~ f^alpha: +2 white phase
// (angle quantization), +1 flicker phase, 0 white rate (angle random walk), -1 flicker rate (bias
// instability), -2 random-walk rate (rate random walk), -3, -4 (rate ramp, for Hadamard).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "imu_log/allan_deviations.h"

namespace isu {

struct NoiseType {
  int alpha = 0;        // the power law's exponent, rounded
  double alpha_estimate = 0.0;
  std::string method;   // "lag-1 acf", "lag-1 acf and R(n)", "R(n)", "R(n) and B1", "B1", "none" (too few averages: white rate assumed)
};

// The noise type of a rate channel at tau = m tau0; `dmax`: the largest number of differences
// (2 for the Allan variances, 3 for Hadamard), which bounds alpha below at -2 dmax + 2... clamped to
// where the deviation's edf is defined (alpha >= -2 for d = 2, >= -4 for d = 3).
NoiseType identify_noise(const Eigen::VectorXd& rate, std::size_t m, int d);
// The same with the rate's phase (phase_of_rate(rate, tau0), any tau0) already formed, and (when the
// caller has it) the overlapping Allan variance at m of that phase with tau0 = 1.
NoiseType identify_noise(const Eigen::VectorXd& rate, const std::vector<double>& phase, std::size_t m, int d,
                         std::optional<double> allan_variance_tau0_1 = std::nullopt);

// Greenhall's edf for N phase points, m, alpha (alpha + 2d > 1), d = 2 or 3.
double greenhall_edf(int alpha, int d, std::size_t m, std::size_t N, bool overlapping, bool modified);

// The exact edf of the discrete estimate for sampled data (white phase, white rate, random-walk
// rate, and for Hadamard the next power law): the terms are a linear filter of a white drive, whose
// autocovariance gives the estimate's variance. nullopt for flicker noise (no discrete form).
std::optional<double> discrete_edf(Deviation dev, int alpha, std::size_t m, std::size_t N);
// The expected variance of a deviation at m (tau0 = 1) for a unit discrete power law: white phase
// x (alpha 2), white rate y (0), y a random walk of unit steps (-2), -4 one summation more; nullopt
// for flicker. The truth a Monte Carlo of the intervals' coverage compares with.
std::optional<double> unit_power_law_variance(Deviation dev, int alpha, std::size_t m);
// Up to this m the exact discrete edf is used where it exists (its cost grows as m²).
inline constexpr std::size_t kDiscreteEdfMaxM = 256;

// The edf of a deviation at m for N phase points and the noise type at m.
double deviation_edf(Deviation dev, int alpha, std::size_t m, std::size_t N);

// The chi-square interval of a deviation: (low, high) at `confidence` (two-sided).
std::pair<double, double> chi2_interval(double deviation, double edf, double confidence);

}  // namespace isu
