#include "chord_balance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace isopart {

Eigen::MatrixXd log_chord_ratios(const ShapeDescriptor& shape) {
  const Eigen::MatrixXd& g = shape.samples.geodesics;
  const int n = std::min<int>(g.rows(), shape.sample_positions.size());
  if (n < static_cast<int>(g.rows())) return {};
  Eigen::MatrixXd ratios(n, n);
  for (int i = 0; i < n; ++i) {
    ratios(i, i) = std::numeric_limits<double>::quiet_NaN();
    for (int k = i + 1; k < n; ++k) {
      const double chord = (shape.sample_positions[i] - shape.sample_positions[k]).norm();
      const double geodesic = g(i, k);  // symmetric
      ratios(i, k) = ratios(k, i) = chord > 0 && geodesic > 0
                                        ? std::log(chord / geodesic)
                                        : std::numeric_limits<double>::quiet_NaN();
    }
  }
  return ratios;
}

std::optional<double> chord_imbalance(const Eigen::MatrixXd& scan_ratios,
                                      const Eigen::MatrixXd& target_ratios,
                                      const ShapeDescriptor& target,
                                      const std::vector<std::pair<int, int>>& pairs,
                                      const ChordBalanceParams& params) {
  if (scan_ratios.size() == 0 || target_ratios.size() == 0) return std::nullopt;
  const Eigen::MatrixXd& g_target = target.samples.geodesics;
  const double longest = params.max_pair_length * target.dense_radius();
  double sum = 0;
  long long count = 0;
  for (std::size_t a = 0; a < pairs.size(); ++a) {
    const auto [i, j] = pairs[a];
    for (std::size_t b = a + 1; b < pairs.size(); ++b) {
      const auto [k, l] = pairs[b];
      if (g_target(j, l) > longest) continue;
      // NaN (a zero chord or geodesic) fails the comparison and is skipped.
      const double difference = std::abs(scan_ratios(i, k) - target_ratios(j, l));
      if (!(difference >= 0)) continue;
      sum += std::min(difference, params.clamp);
      ++count;
    }
  }
  if (count == 0) return std::nullopt;
  return sum / static_cast<double>(count);
}

std::optional<double> chord_imbalance(const ShapeDescriptor& scan, const ShapeDescriptor& target,
                                      const std::vector<std::pair<int, int>>& pairs,
                                      const ChordBalanceParams& params) {
  return chord_imbalance(log_chord_ratios(scan), log_chord_ratios(target), target, pairs, params);
}

}  // namespace isopart
