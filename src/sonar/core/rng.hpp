#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

namespace sonar::core {

/// Seeded pseudo-random generator (xoshiro256** seeded through splitmix64) with its
/// own distributions, so a seed gives the same sequence on every platform and
/// standard library (std:: distributions are implementation-defined).
/// Not thread-safe: give each thread or component its own instance.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  /// A generator for a sub-stream, e.g. Rng(seed).fork(attempt): independent of,
  /// and not advancing, this one.
  Rng fork(std::uint64_t stream) const;

  std::uint64_t nextU64();
  /// Uniform in [0, 1).
  double uniform01();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi);
  /// Uniform integer in [lo, hi] (inclusive); lo <= hi.
  int uniformInt(int lo, int hi);
  /// True with probability p.
  bool bernoulli(double p);
  /// Index drawn with probability proportional to weights (all >= 0, sum > 0).
  std::size_t weightedIndex(const std::vector<double>& weights);
  /// Standard normal draw (Box-Muller).
  double normal(double mean, double stddev);

 private:
  std::uint64_t seed_;
  std::uint64_t state_[4];
};

/// Mixes two 64-bit values into one seed (for per-episode / per-attempt seeds).
std::uint64_t mixSeed(std::uint64_t a, std::uint64_t b);

/// A stable 64-bit hash of a string (FNV-1a), e.g. a seed from a scene name.
std::uint64_t hashString(std::string_view text);

}  // namespace sonar::core
