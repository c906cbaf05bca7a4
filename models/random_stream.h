#pragma once
/// \file
/// The random stream of one Monte Carlo trial. It depends only on the seed and the trial
/// index (never on the thread that runs the trial or on the shard), so a run gives the same
/// numbers with any number of threads and its shards merge into the single run.
/// xoshiro256++ seeded through splitmix64; normals by the polar (Marsaglia) method, which
/// is defined here, not by the standard library, so results agree across platforms.
#include <cmath>
#include <cstdint>

namespace isu {

/// A reproducible random stream (xoshiro256**): one per seed and trial index, independent of threads.
class RandomStream {
 public:
  /// The stream of trial `trial` of seed `seed`.
  RandomStream(std::uint64_t seed, std::uint64_t trial) {
    std::uint64_t x = seed ^ (0x9E3779B97F4A7C15ULL * (trial + 1));
    for (auto& s : s_) s = splitmix64(x);
  }

  /// Uniform on [0, 1) with 53 random bits.
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }

  /// A standard normal variate (the polar method, its spare kept).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, r2;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      r2 = u * u + v * v;
    } while (r2 >= 1.0 || r2 == 0.0);
    const double f = std::sqrt(-2.0 * std::log(r2) / r2);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }

 private:
  static std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace isu
