#pragma once
/// \file
/// The deviations frequency-stability laboratories compute (NIST SP 1065, Riley 2008; IEEE Std 952
/// Annex C), of a rate channel y (n samples at tau0) through its phase x (the integrated rate,
/// N = n + 1 points, x_{i+1} = x_i + y_i tau0), at tau = m tau0:
///   oadev  overlapping Allan:    sum_{i<N-2m} (x_{i+2m} - 2x_{i+m} + x_i)^2 / (2 tau^2 (N - 2m))
///   mdev   modified Allan:       sum_{j<=N-3m} (sum_{i=j}^{j+m-1} (x_{i+2m} - 2x_{i+m} + x_i))^2 / (2 m^2 tau^2 (N - 3m + 1))
///   ohdev  overlapping Hadamard: sum_{i<N-3m} (x_{i+3m} - 3x_{i+2m} + 3x_{i+m} - x_i)^2 / (6 tau^2 (N - 3m))
///          (blind to a rate ramp: the deviation of drift-dominated gyros)
///   totdev total (Howe's TOTVAR): the oadev sum over i = 1 .. N-2 of the phase extended at both ends by
///          reflection, x*_{-j} = 2 x_0 - x_j, x*_{N-1+j} = 2 x_{N-1} - x_{N-1-j}, over 2 tau^2 (N - 2)
/// each O(N) per tau from running sums. tau sets: octave (m = 1, 2, 4, ...), decade (1, 2, 4 per
/// decade), all (every m), dense (about 20 log-spaced m per decade), each up to the largest m the
/// deviation allows with at least a few terms.
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace isu {

/// The deviations above.
enum class Deviation { kOverlappingAllan, kModifiedAllan, kOverlappingHadamard, kTotal };
const char* deviation_name(Deviation d);  ///< "oadev", "mdev", "ohdev", "totdev"
/// "oadev,mdev" -> the list; InputError naming `field` and what is allowed.
std::vector<Deviation> parse_deviations(const std::string& text, const std::string& field);

/// The tau sets above.
enum class TauSet { kOctave, kDecade, kAll, kDense };
/// The set a name gives ("octave", "decade", "all", "dense"); InputError naming `field` otherwise.
TauSet parse_tau_set(const std::string& text, const std::string& field);
/// "octave", "decade", "all" or "dense".
const char* tau_set_name(TauSet t);

/// The averaging factors of a set for n rate samples and a deviation (largest: 4m <= n for oadev and
/// totdev, 3m <= n - 2 for mdev and ohdev, so that every estimate has several terms).
/// `all` is refused (InputError naming --taus) beyond kMaxAllTaus averaging factors.
inline constexpr std::size_t kMaxAllTaus = 10000;
/// The averaging factors m of `set` for `n` rate samples and deviation `d`.
std::vector<std::size_t> averaging_factors(std::size_t n, TauSet set, Deviation d);

/// The phase of mean-removed rate samples (the deviations do not see a constant rate; removing it
/// keeps the sums' round-off small).
std::vector<double> phase_of_rate(const Eigen::VectorXd& rate, double tau0_s);

/// The variance of a deviation at tau = m tau0 from the phase (N points).
double deviation_variance(const std::vector<double>& phase, std::size_t m, double tau0_s, Deviation d);

}  // namespace isu
