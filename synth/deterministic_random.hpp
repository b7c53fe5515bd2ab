// A small, platform-independent random source for the synthetic collections: the same
// seed gives the same numbers with any standard library (std distributions do not).
#pragma once

#include <cstdint>
#include <string_view>

namespace isopart::synth {

// A seed for one independent stream, derived from the collection seed and a label
// (e.g. class name and "pose") and an index, so streams do not depend on each other.
std::uint64_t derive_seed(std::uint64_t seed, std::string_view label, std::uint64_t index = 0);

class DeterministicRandom {
 public:
  explicit DeterministicRandom(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next_bits();                // splitmix64
  double uniform();                         // in [0, 1)
  double uniform(double low, double high);  // in [low, high)
  int below(int count);                     // in [0, count), count > 0
  bool chance(double probability);

 private:
  std::uint64_t state_;
};

}  // namespace isopart::synth
