// splitmix64 stream and FNV-1a seed derivation.
#include "deterministic_random.hpp"

namespace isopart::synth {

namespace {

std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

std::uint64_t derive_seed(std::uint64_t seed, std::string_view label, std::uint64_t index) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;  // FNV-1a offset basis
  for (const char c : label) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return mix(mix(seed ^ hash) + index * 0x9e3779b97f4a7c15ULL);
}

std::uint64_t DeterministicRandom::next_bits() {
  state_ += 0x9e3779b97f4a7c15ULL;
  return mix(state_);
}

double DeterministicRandom::uniform() {
  return static_cast<double>(next_bits() >> 11) * (1.0 / 9007199254740992.0);  // 2^-53
}

double DeterministicRandom::uniform(double low, double high) {
  return low + (high - low) * uniform();
}

int DeterministicRandom::below(int count) {
  return static_cast<int>(uniform() * count) % count;
}

bool DeterministicRandom::chance(double probability) {
  return uniform() < probability;
}

}  // namespace isopart::synth
