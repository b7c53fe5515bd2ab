// An exact position as a hash key, for finding points by their coordinates bit for bit
// (-0 and +0 are the same point).
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>

namespace isopart {

struct PositionKey {
  std::array<std::uint64_t, 3> bits;
  bool operator==(const PositionKey&) const = default;
};

struct PositionHash {
  std::size_t operator()(const PositionKey& key) const {
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (const std::uint64_t b : key.bits) h = (h ^ b) * 0xff51afd7ed558ccdull, h ^= h >> 32;
    return h;
  }
};

inline PositionKey key_of(double x, double y, double z) {
  return {{std::bit_cast<std::uint64_t>(x + 0.0), std::bit_cast<std::uint64_t>(y + 0.0),
           std::bit_cast<std::uint64_t>(z + 0.0)}};
}

}  // namespace isopart
