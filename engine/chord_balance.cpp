#include "chord_balance.hpp"

#include <algorithm>
#include <cmath>

namespace isopart {

std::optional<double> chord_imbalance(const ShapeDescriptor& scan, const ShapeDescriptor& target,
                                      const std::vector<std::pair<int, int>>& pairs,
                                      const ChordBalanceParams& params) {
  const auto has_position = [](const ShapeDescriptor& shape, int sample) {
    return sample < static_cast<int>(shape.sample_positions.size());
  };
  const double longest = params.max_pair_length * target.dense_radius();
  double sum = 0;
  long long count = 0;
  for (std::size_t a = 0; a < pairs.size(); ++a) {
    const auto [i, j] = pairs[a];
    if (!has_position(scan, i) || !has_position(target, j)) return std::nullopt;
    for (std::size_t b = a + 1; b < pairs.size(); ++b) {
      const auto [k, l] = pairs[b];
      const double g_target = target.samples.geodesics(j, l);
      const double g_scan = scan.samples.geodesics(i, k);
      if (g_target <= 0 || g_target > longest || g_scan <= 0) continue;
      if (!has_position(scan, k) || !has_position(target, l)) return std::nullopt;
      const double c_scan = (scan.sample_positions[i] - scan.sample_positions[k]).norm();
      const double c_target = (target.sample_positions[j] - target.sample_positions[l]).norm();
      if (c_scan <= 0 || c_target <= 0) continue;
      sum += std::min(std::abs(std::log((c_scan / g_scan) / (c_target / g_target))), params.clamp);
      ++count;
    }
  }
  if (count == 0) return std::nullopt;
  return sum / static_cast<double>(count);
}

}  // namespace isopart
