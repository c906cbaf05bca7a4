#include "simulate/word_length.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace isu {

double power_of_two_range(double x) {
  x = std::abs(x);
  if (x == 0.0 || !std::isfinite(x)) return 1.0;
  int e = 0;
  const double m = std::frexp(x, &e);  // x = m 2^e, m in [0.5, 1)
  return m == 0.5 ? x : std::ldexp(1.0, e);
}

double reduce_to_word(double x, double range, int bits, WordRounding rounding) {
  if (bits <= 0) return x;
  const double lsb = std::ldexp(range, 1 - bits);
  const double steps = x / lsb;
  double kept = rounding == WordRounding::kTruncate ? std::trunc(steps) : std::nearbyint(steps);
  const double top = std::ldexp(1.0, bits - 1) - 1.0;  // saturate rather than wrap
  kept = std::clamp(kept, -top, top);
  return kept * lsb;
}

Eigen::VectorXd apply_with_word_length(const Eigen::MatrixXd& M, const Eigen::Ref<const Eigen::VectorXd>& X, const Eigen::VectorXd& b,
                                       int bits, WordRounding rounding, const std::vector<double>& x_range,
                                       const std::vector<double>& y_range) {
  Eigen::VectorXd y;
  apply_with_word_length(M, X, b, bits, rounding, x_range, y_range, y);
  return y;
}

void apply_with_word_length(const Eigen::MatrixXd& M, const Eigen::Ref<const Eigen::VectorXd>& X, const Eigen::VectorXd& b,
                            int bits, WordRounding rounding, const std::vector<double>& x_range,
                            const std::vector<double>& y_range, Eigen::VectorXd& y) {
  if (bits <= 0) {
    // What M * X + b evaluates to: the product into a zeroed vector, then the sum; here without
    // its temporary (the allocations, contended between threads, were a tenth of a trial).
    y.setZero(M.rows());
    y.noalias() += M * X;
    y += b;
    return;
  }
  y.resize(M.rows());
  for (int i = 0; i < M.rows(); ++i) {
    // The range of row i of M over the X entries of each range.
    std::map<double, double> m_range;
    for (int j = 0; j < M.cols(); ++j) m_range[x_range[std::size_t(j)]] = std::max(m_range[x_range[std::size_t(j)]], std::abs(M(i, j)));
    for (auto& [xr, m] : m_range) m = power_of_two_range(m);
    const double yr = y_range[std::size_t(i)];
    double sum = reduce_to_word(b[i], yr, bits, rounding);
    for (int j = 0; j < M.cols(); ++j) {
      const double xr = x_range[std::size_t(j)], mr = m_range[xr];
      const double product = reduce_to_word(M(i, j), mr, bits, rounding) * reduce_to_word(X[j], xr, bits, rounding);
      sum = reduce_to_word(sum + reduce_to_word(product, mr * xr, bits, rounding), yr, bits, rounding);
    }
    y[i] = sum;
  }
}

}  // namespace isu
