#include "imu_log/allan_deviations.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <nlohmann/json.hpp>

#include "models/input_error.h"
#include "models/json_fields.h"

namespace isu {

const char* deviation_name(Deviation d) {
  switch (d) {
    case Deviation::kOverlappingAllan: return "oadev";
    case Deviation::kModifiedAllan: return "mdev";
    case Deviation::kOverlappingHadamard: return "ohdev";
    case Deviation::kTotal: return "totdev";
  }
  return "oadev";
}

std::vector<Deviation> parse_deviations(const std::string& text, const std::string& field) {
  std::vector<Deviation> out;
  std::size_t start = 0;
  for (;;) {
    const auto c = text.find(',', start);
    const std::string item = text.substr(start, c == std::string::npos ? std::string::npos : c - start);
    bool found = false;
    for (const Deviation d : {Deviation::kOverlappingAllan, Deviation::kModifiedAllan, Deviation::kOverlappingHadamard, Deviation::kTotal})
      if (item == deviation_name(d)) {
        if (std::find(out.begin(), out.end(), d) != out.end())
          throw InputError(field, "\"" + excerpt(item) + "\" given twice; allowed: each of oadev, mdev, ohdev, totdev once");
        out.push_back(d), found = true;
      }
    if (!found) {
      const std::string guess = did_you_mean(item, {"oadev", "mdev", "ohdev", "totdev"});
      throw InputError(field, "\"" + excerpt(item) + "\"" + (guess.empty() ? "" : " (did you mean \"" + guess + "\"?)") +
                                  "; allowed: oadev, mdev, ohdev, totdev (comma-separated)");
    }
    if (c == std::string::npos) break;
    start = c + 1;
  }
  return out;
}

TauSet parse_tau_set(const std::string& text, const std::string& field) {
  for (const TauSet t : {TauSet::kOctave, TauSet::kDecade, TauSet::kAll, TauSet::kDense})
    if (text == tau_set_name(t)) return t;
  throw InputError(field, "\"" + excerpt(text) + "\"; allowed: octave, decade, all, dense");
}

const char* tau_set_name(TauSet t) {
  switch (t) {
    case TauSet::kOctave: return "octave";
    case TauSet::kDecade: return "decade";
    case TauSet::kAll: return "all";
    case TauSet::kDense: return "dense";
  }
  return "octave";
}

std::vector<std::size_t> averaging_factors(std::size_t n, TauSet set, Deviation d) {
  const bool three = d == Deviation::kModifiedAllan || d == Deviation::kOverlappingHadamard;
  const std::size_t max_m = three ? (n >= 5 ? (n - 2) / 3 : 0) : n / 4;
  std::vector<std::size_t> out;
  if (max_m == 0) return out;
  switch (set) {
    case TauSet::kOctave:
      for (std::size_t m = 1; m <= max_m; m *= 2) out.push_back(m);
      break;
    case TauSet::kDecade:
      for (std::size_t decade = 1; decade <= max_m; decade *= 10)
        for (const std::size_t k : {1, 2, 4})
          if (k * decade <= max_m) out.push_back(k * decade);
      break;
    case TauSet::kAll:
      // Every tau costs a pass over the log: all of a long log's would take hours.
      if (max_m > kMaxAllTaus)
        throw InputError("--taus", "all: " + std::to_string(max_m) + " taus for " + std::to_string(n) + " samples; allowed: at most " +
                                       std::to_string(kMaxAllTaus) + " (a shorter part with --start/--end, or --taus dense)");
      for (std::size_t m = 1; m <= max_m; ++m) out.push_back(m);
      break;
    case TauSet::kDense: {
      std::set<std::size_t> ms;
      for (double e = 0.0;; e += 0.05) {  // 20 per decade
        const auto m = std::size_t(std::llround(std::pow(10.0, e)));
        if (m > max_m) break;
        ms.insert(m);
      }
      out.assign(ms.begin(), ms.end());
      break;
    }
  }
  return out;
}

std::vector<double> phase_of_rate(const Eigen::VectorXd& y, double tau0) {
  const double mean = y.size() ? y.mean() : 0.0;
  std::vector<double> x(std::size_t(y.size()) + 1, 0.0);
  // Kahan-compensated: an hour at 100 Hz is 360 000 terms.
  double c = 0.0;
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    const double v = (y[i] - mean) * tau0 - c;
    const double t = x[std::size_t(i)] + v;
    c = (t - x[std::size_t(i)]) - v;
    x[std::size_t(i) + 1] = t;
  }
  return x;
}

double deviation_variance(const std::vector<double>& x, std::size_t m, double tau0, Deviation d) {
  const std::size_t N = x.size();
  const double tau = double(m) * tau0;
  switch (d) {
    case Deviation::kOverlappingAllan: {
      double s = 0.0;
      for (std::size_t i = 0; i + 2 * m < N; ++i) {
        const double v = x[i + 2 * m] - 2.0 * x[i + m] + x[i];
        s += v * v;
      }
      return s / (2.0 * tau * tau * double(N - 2 * m));
    }
    case Deviation::kModifiedAllan: {
      // The inner sums of m second differences, slid along by one: O(N).
      if (N < 3 * m + 1) return 0.0;
      double inner = 0.0;
      for (std::size_t i = 0; i < m; ++i) inner += x[i + 2 * m] - 2.0 * x[i + m] + x[i];
      double s = inner * inner;
      for (std::size_t j = 1; j <= N - 3 * m; ++j) {
        const std::size_t add = j + m - 1, drop = j - 1;
        inner += (x[add + 2 * m] - 2.0 * x[add + m] + x[add]) - (x[drop + 2 * m] - 2.0 * x[drop + m] + x[drop]);
        s += inner * inner;
      }
      return s / (2.0 * double(m) * double(m) * tau * tau * double(N - 3 * m + 1));
    }
    case Deviation::kOverlappingHadamard: {
      double s = 0.0;
      for (std::size_t i = 0; i + 3 * m < N; ++i) {
        const double v = x[i + 3 * m] - 3.0 * x[i + 2 * m] + 3.0 * x[i + m] - x[i];
        s += v * v;
      }
      return s / (6.0 * tau * tau * double(N - 3 * m));
    }
    case Deviation::kTotal: {
      // x* at index k (k from -(N-2) to 2N-3): reflected about both end points.
      const long n = long(N);
      auto at = [&](long k) {
        if (k < 0) return 2.0 * x[0] - x[std::size_t(-k)];
        if (k > n - 1) return 2.0 * x[std::size_t(n - 1)] - x[std::size_t(2 * (n - 1) - k)];
        return x[std::size_t(k)];
      };
      double s = 0.0;
      for (long i = 1; i <= n - 2; ++i) {
        const double v = at(i - long(m)) - 2.0 * at(i) + at(i + long(m));
        s += v * v;
      }
      return s / (2.0 * tau * tau * double(N - 2));
    }
  }
  return 0.0;
}

}  // namespace isu
