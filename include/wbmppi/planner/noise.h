#pragma once
/// @file
/// Deterministic Gaussian noise keyed by (seed, iteration, sample).

#include <cstdint>

namespace wbmppi {

/// A small counter-seeded generator (SplitMix64 seeding a xoshiro256** state) with Box–Muller
/// normals. The stream of a sample depends only on its key, so results never depend on which thread
/// draws it. Pure arithmetic: no allocation, identical output on every platform.
class NoiseStream {
 public:
  NoiseStream(std::uint64_t seed, std::uint64_t iteration, std::uint64_t sample);

  /// Uniform in [0, 1) with 53 random bits.
  double Uniform();
  /// Standard normal N(0, 1).
  double Normal();

 private:
  std::uint64_t Next();
  std::uint64_t s_[4];
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace wbmppi
