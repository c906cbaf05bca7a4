#pragma once
// Computer word length in the estimation arithmetic (Section 5.3.3, Table 5-4), as the
// fixed-point arithmetic of the source's era: a quantity with range +-S (S a power of two,
// the smallest above the largest value it takes) is held in `bits` bits including the sign,
// so its least significant bit is S / 2^(bits-1). The source cut the excess bits off
// (truncation toward zero); modern machines round to nearest. In y = M X + b every operand
// (M, X, b), every product and every partial sum is reduced, in the order a simple machine
// evaluates it. bits = 0: unrestricted (double precision).
//
// Why fixed point: with a floating mantissa the small horizontal components of g keep
// their relative precision and 15 bits cost nothing, against the source's finding.
#include <vector>

#include <Eigen/Core>

#include "simulate/sim_config.h"

namespace isu {

// The smallest power of two >= |x| (1 for x = 0).
double power_of_two_range(double x);

double reduce_to_word(double x, double range, int bits, WordRounding rounding);

// Ranges: of each entry of X, of each output y_i (and its partial sums and b_i). M's
// range is taken per output row and per block of X entries sharing a range.
Eigen::VectorXd apply_with_word_length(const Eigen::MatrixXd& M, const Eigen::Ref<const Eigen::VectorXd>& X, const Eigen::VectorXd& b,
                                       int bits, WordRounding rounding, const std::vector<double>& x_range,
                                       const std::vector<double>& y_range);
// The same into y, whose storage is reused (bits = 0: y = M X + b as Eigen evaluates it, bit for bit).
void apply_with_word_length(const Eigen::MatrixXd& M, const Eigen::Ref<const Eigen::VectorXd>& X, const Eigen::VectorXd& b,
                            int bits, WordRounding rounding, const std::vector<double>& x_range,
                            const std::vector<double>& y_range, Eigen::VectorXd& y);

}  // namespace isu
