// Seeded random streams. Every component draws from its own stream derived
// from (root seed, episode index, component name), so adding draws in one
// component never changes another's numbers. The engine (xoshiro256**) and
// the distributions are our own, so results do not depend on the standard
// library's unspecified distribution algorithms.
#pragma once

#include <cstdint>
#include <string_view>

namespace pb {

uint64_t DeriveSeed(uint64_t root_seed, uint64_t episode, std::string_view component);

class Rng {
 public:
  explicit Rng(uint64_t seed);
  static Rng Stream(uint64_t root_seed, uint64_t episode, std::string_view component) {
    return Rng(DeriveSeed(root_seed, episode, component));
  }

  uint64_t NextU64();
  double Uniform();                          // [0, 1)
  double Uniform(double lo, double hi);      // [lo, hi)
  int UniformInt(int lo, int hi);            // inclusive
  double Normal(double mean = 0.0, double stddev = 1.0);
  bool Bernoulli(double p);
  // A child stream for a sub-component (e.g. one organ of a plant).
  Rng Fork(std::string_view name);

 private:
  uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace pb
