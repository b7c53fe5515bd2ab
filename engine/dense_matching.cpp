#include "dense_matching.hpp"

#include <algorithm>
#include <cmath>

#include "assignment.hpp"
#include "distortion.hpp"

namespace isopart {

DenseMatch dense_match(const ShapeDescriptor& source, const ShapeDescriptor& target,
                       const std::vector<std::pair<int, int>>& trusted, double kappa,
                       double target_radius) {
  int source_needed = 0, target_needed = 0;  // the trusted samples must be in the sets
  for (const auto& [s, t] : trusted) {
    source_needed = std::max(source_needed, s + 1);
    target_needed = std::max(target_needed, t + 1);
  }
  const int source_count = source.samples.prefix_with_radius(kappa * target_radius, source_needed);
  const int target_count = target.samples.prefix_with_radius(target_radius, target_needed);
  const Eigen::MatrixXd& gs = source.samples.geodesics;
  const Eigen::MatrixXd& gt = target.samples.geodesics;
  const double target_max = target.samples.max_geodesic;

  // c_ij = d_iso^(2)(ŝ_i, t̂_j) with §' = the trusted map (eq. 5), source geodesics
  // brought to the target's scale and both normalised by the target's max geodesic.
  Eigen::MatrixXd cost(source_count, target_count);
  for (int i = 0; i < source_count; ++i)
    for (int j = 0; j < target_count; ++j) {
      double sum = 0;
      for (const auto& [s, t] : trusted) sum += std::abs(gs(i, s) / kappa - gt(j, t));
      cost(i, j) = sum / static_cast<double>(trusted.size()) / target_max;
    }

  const std::vector<int> column_of_row = min_cost_assignment(cost);
  DenseMatch match;
  match.source_dense_samples = source_count;
  match.target_dense_samples = target_count;
  for (int i = 0; i < source_count; ++i)
    if (column_of_row[i] >= 0) match.pairs.emplace_back(i, column_of_row[i]);
  match.dhat_iso = dense_distortion(gs, gt, match.pairs, kappa, target_max);
  return match;
}

}  // namespace isopart
