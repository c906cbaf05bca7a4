#pragma once
/// \file
/// Section 4.3 and Section 6: from the statistics (or bounds) of independent inputs to
/// the statistics (or bounds) of the 18 outputs dT (9) and dT T^t (9).
///   one-sigma:  Sigma_out = J Sigma_in J^t          (correlated inputs allowed)
///   worst case: bound_out = sum_i |J_i| bound_i     (each input at its bound, worst signs)
/// and each input's share of each output (variance share, or share of the bound sum).
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "budget/error_measures.h"

namespace isu {

/// How an input's size reads in the JSON ("0.1 deg/h", "1 pulse in 60 s"): formatted only when
/// written, because a budget builds hundreds of inputs per case and most runs print none of them.
struct SizeDisplay {
  double value = 0.0;       ///< in `unit`
  const char* unit = "";  ///< after a space, unless empty
  const char* suffix = "";  ///< e.g. " (rms of the average)"
  double over_s = 0.0;      ///< > 0: "<value> <unit> in <over_s> s" (a readout error over the data time)
  /// The size as the JSON writes it: "0.1 deg/h".
  std::string text() const;
};

/// One input of the propagation: its name and its column of the 18 x 1 Jacobian
/// (rows 0..8 dT, 9..17 dT T^t, row-major), its one-sigma or bound (in display units too).
/// The name views storage that outlives every result (the static tables of names).
struct PropagationInput {
  std::string_view name;  ///< The input's name (a coefficient, a readout error, a mirror angle).
  Eigen::Matrix<double, 18, 1> J;  ///< Its column of the Jacobian: d(dT, dT T^t) / d(input).
  double size = 0.0;  ///< one-sigma or bound, SI
  SizeDisplay display;  ///< the input's size with its unit, for the JSON
};

/// The shares reported per contributor: of the three rotation components, the cone
/// angles and the total rotation.
struct ContributorShare {
  std::string_view name;  ///< as PropagationInput::name
  SizeDisplay display;  ///< The contributor's size with its unit.
  ///@{
  /// Its share of each of dT T^t 12, 13, 23, the cone angles up, east, north, and the total rotation.
  double dTTt_12 = 0, dTTt_13 = 0, dTTt_23 = 0, up = 0, east = 0, north = 0, total = 0;
  ///@}
};

/// The error measures of one part of a budget: dT, dT T^t, the cone angles, the total rotation and the contributors.
struct ErrorBlock {
  Mat3 dT = Mat3::Zero();    ///< per element: one-sigma (rms) or bound
  Mat3 dTTt = Mat3::Zero();  ///< per element of dT T^t: one-sigma (rms) or bound
  ConeAngles cone;  ///< The cone angles about up, east and north (rad).
  double total = 0.0;  ///< The total rotation angle (rad).
  std::vector<ContributorShare> contributors;  ///< sorted by share of the total, largest first
  double correlation_share_total = 0.0;         ///< one-sigma with correlated inputs: the part not attributable
};

/// One-sigma block. `covariance` is over the inputs (size n x n); pass an empty matrix
/// for independent inputs with one-sigma `size`.
ErrorBlock propagate_one_sigma(const std::vector<PropagationInput>& inputs, const Eigen::MatrixXd& covariance);
/// The worst-case block: each output bounded by the sum of its inputs' |J_i| bound_i.
ErrorBlock propagate_worst_case(const std::vector<PropagationInput>& inputs);

/// The attainable worst case of the measures over the box of inputs (each within +-its bound).
/// propagate_worst_case bounds each dT T^t element by its own worst signs, and the cone angles and
/// total rotation computed from those per-element bounds mix sign choices that no single set of
/// inputs makes: an upper bound. Here each measure is maximised over the inputs themselves. The
/// measures are norms of linear functions of the inputs, so convex, and the maximum over the box
/// is at one of its vertices: the 2^(n-1) sign patterns are enumerated (a pattern and its negative
/// give the same norms). The azimuth |(dT T^t)23| is linear, so its bound is attained already.
struct AttainableWorstCase {
  ConeAngles cone;  ///< The attainable cone angles (rad).
  double total = 0.0;  ///< The attainable total rotation (rad).
  double azimuth = 0.0;  ///< The attainable azimuth error (rad).
  std::vector<int> total_signs;  ///< per input, +1 or -1: the vertex of the largest total rotation
};
inline constexpr int kMaxAttainableInputs = 20;  ///< 2^19 vertices at most
/// Throws std::invalid_argument for more than kMaxAttainableInputs inputs.
AttainableWorstCase attainable_worst_case(const std::vector<PropagationInput>& inputs);

}  // namespace isu
