// Portable seeded random streams.
//
// Results must be identical on every machine and standard library, so taskff does not
// use std::*_distribution (their algorithms are implementation-defined). Rng is
// xoshiro256** seeded by splitmix64; Uniform uses the top 53 bits; Normal is the
// Box–Muller transform. DeriveSeed gives each named stream (tasks, noise,
// self-excitation, held-out set) its own seed, so changing one leaves the others.
#pragma once

#include <cstdint>
#include <string_view>

namespace taskff {

/// Seed of the stream `name` derived from the experiment seed (FNV-1a of the name,
/// mixed by splitmix64).
std::uint64_t DeriveSeed(std::uint64_t seed, std::string_view name);

class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  std::uint64_t Next();
  /// Uniform in [0, 1).
  double Uniform();
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Standard normal.
  double Normal();

  /// The complete state (four words, the cached normal and its flag), to save and
  /// restore a stream exactly.
  struct State {
    std::uint64_t s[4];
    double spare_normal;
    bool has_spare;
  };
  State state() const;
  void set_state(const State& state);

 private:
  std::uint64_t s_[4];
  double spare_normal_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace taskff
