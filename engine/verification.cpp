#include "verification.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace isopart {

double verified_merit(const Verification& v) {
  return v.score * v.pair_consistency;
}

std::vector<std::pair<int, int>> verified_pairs(const std::vector<std::pair<int, int>>& pairs,
                                                const Verification& v) {
  std::vector<std::pair<int, int>> inliers;
  for (std::size_t i = 0; i < pairs.size(); ++i)
    if (v.inlier[i]) inliers.push_back(pairs[i]);
  return inliers;
}

Verification verify_correspondence(const ShapeDescriptor& source, const ShapeDescriptor& target,
                                   const std::vector<std::pair<int, int>>& pairs, double kappa,
                                   const DenseSets& sets, const VerificationParams& params) {
  Verification v;
  const int n = static_cast<int>(pairs.size());
  v.inlier.assign(n, 0);
  const double diameter = target.samples.max_geodesic;
  if (n < 2 || kappa <= 0 || diameter <= 0) return v;
  const Eigen::MatrixXd& gs = source.samples.geodesics;
  const Eigen::MatrixXd& gt = target.samples.geodesics;

  // 1. Consistency of every pair of correspondences.
  const double shorter = params.shorter * diameter, longer = params.longer * diameter;
  const double truncation = params.truncation * diameter;
  std::vector<int> support(n, 0);
  long long consistent = 0;
  double truncated_sum = 0;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      const double e =
          gs(pairs[a].first, pairs[b].first) / kappa - gt(pairs[a].second, pairs[b].second);
      truncated_sum += std::min(std::abs(e), truncation);
      if (e >= -shorter && e <= longer) {
        ++support[a];
        ++support[b];
        ++consistent;
      }
    }
  v.pair_consistency = static_cast<double>(consistent) / (n * (n - 1) / 2.0);
  v.fit = truncated_sum / (n * (n - 1) / 2.0) / diameter;
  std::vector<int> inlier_images;
  std::vector<double> inlier_reach;  // target units
  std::vector<char> matched(gt.rows(), 0);
  for (int a = 0; a < n; ++a)
    if (support[a] >= params.inlier_support * (n - 1)) {
      v.inlier[a] = 1;
      ++v.inliers;
      inlier_images.push_back(pairs[a].second);
      inlier_reach.push_back(source.boundary_distance(pairs[a].first) / kappa);
      matched[pairs[a].second] = 1;
    }

  // 2. Target samples the scan vouches for but the map leaves without a preimage.
  const double covered = params.covered * sets.target_radius;
  const int target_samples = std::min<int>(sets.target_samples, gt.rows());
  for (int t = 0; t < target_samples && !inlier_images.empty(); ++t) {
    if (matched[t]) continue;
    double nearest = std::numeric_limits<double>::infinity();
    bool within_reach = false;
    for (std::size_t a = 0; a < inlier_images.size(); ++a) {
      const double d = gt(t, inlier_images[a]);
      nearest = std::min(nearest, d);
      within_reach = within_reach || d + covered < inlier_reach[a];
    }
    if (nearest > covered && within_reach) ++v.unexplained;
  }
  v.score = static_cast<double>(v.inliers) / (std::max(sets.source_samples, n) + v.unexplained);
  return v;
}

double robust_scale_factor(const Eigen::MatrixXd& source_geodesics,
                           const Eigen::MatrixXd& target_geodesics,
                           const std::vector<std::pair<int, int>>& pairs, double quantile) {
  // sum |g_S u - g_T| over pairs is least at the weighted median of g_T / g_S with weights
  // g_S; kappa = 1 / u.
  std::vector<std::pair<double, double>> ratios;  // (g_T / g_S, g_S)
  double total = 0;
  const int n = static_cast<int>(pairs.size());
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      const double gs = source_geodesics(pairs[a].first, pairs[b].first);
      if (gs <= 0) continue;
      ratios.emplace_back(target_geodesics(pairs[a].second, pairs[b].second) / gs, gs);
      total += gs;
    }
  // The first ratio, in ascending order, at which the weight so far reaches half the
  // total: found by selection (expected linear time) rather than a full sort.
  auto lo = ratios.begin(), hi = ratios.end();
  double below = 0;  // weight of the ratios before lo
  while (lo != hi) {
    const auto mid = lo + (hi - lo) / 2;
    std::nth_element(lo, mid, hi);
    double left = 0;
    for (auto r = lo; r != mid; ++r) left += r->second;
    if (below + left >= quantile * total) {
      hi = mid;
    } else if (below + left + mid->second >= quantile * total) {
      return mid->first > 0 ? 1 / mid->first : 0;
    } else {
      below += left + mid->second;
      lo = mid + 1;
    }
  }
  return 0;
}

}  // namespace isopart
