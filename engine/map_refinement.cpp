#include "map_refinement.hpp"

#include <algorithm>
#include <cmath>

#include "assignment.hpp"

namespace isopart {
namespace {

int needed_prefix(const std::vector<std::pair<int, int>>& pairs, bool source_side) {
  int needed = 0;
  for (const auto& [s, t] : pairs) needed = std::max(needed, (source_side ? s : t) + 1);
  return needed;
}

// Mean truncated anchor disagreement of every (source sample, target sample) pair.
Eigen::MatrixXd anchor_costs(const Eigen::MatrixXd& gs, const Eigen::MatrixXd& gt, int source_count,
                             int target_count, const std::vector<std::pair<int, int>>& anchors,
                             double kappa, double truncation) {
  Eigen::ArrayXXd cost = Eigen::ArrayXXd::Zero(source_count, target_count);
  Eigen::ArrayXd s(source_count);
  for (const auto& [a, b] : anchors) {
    s = gs.col(a).head(source_count).array() / kappa;
    // Column by column: each is one vectorised pass over the source samples, no temporary.
    for (int t = 0; t < target_count; ++t) cost.col(t) += (s - gt(t, b)).abs().min(truncation);
  }
  return (cost / static_cast<double>(anchors.size())).matrix();
}

}  // namespace

RefinedMap refine_dense_map(const ShapeDescriptor& source, const ShapeDescriptor& target,
                            const std::vector<std::pair<int, int>>& seed, double kappa,
                            double target_radius, const RefinementParams& params) {
  const Eigen::MatrixXd& gs = source.samples.geodesics;
  const Eigen::MatrixXd& gt = target.samples.geodesics;
  const double diameter = target.samples.max_geodesic;
  const int target_count =
      target.samples.prefix_with_radius(target_radius, needed_prefix(seed, false));

  RefinedMap best;
  std::vector<std::pair<int, int>> anchors = seed;
  // Round 0 is the paper's dense map: untruncated costs against the seed (eq. 5).
  double truncation = std::numeric_limits<double>::infinity();
  for (int round = 0; round <= params.rounds; ++round) {
    const int source_count =
        source.samples.prefix_with_radius(kappa * target_radius, needed_prefix(anchors, true));
    const Eigen::MatrixXd cost =
        anchor_costs(gs, gt, source_count, target_count, anchors, kappa, truncation);
    // Round 0 is the paper's exact one-to-one assignment; later rounds send each scan
    // sample to its least-cost stored sample. The two sample sets are different point
    // sets, so a one-to-one assignment forces local permutations that scramble the
    // orientation frames (measured: fewer right candidates, more flips).
    std::vector<int> column_of_row;
    if (round > 0) {
      column_of_row.resize(source_count);
      for (int i = 0; i < source_count; ++i) cost.row(i).minCoeff(&column_of_row[i]);
    } else {
      column_of_row = min_cost_assignment(cost);
    }
    RefinedMap map;
    map.source_dense_samples = source_count;
    map.target_dense_samples = target_count;
    map.rounds = round;
    for (int i = 0; i < source_count; ++i)
      if (column_of_row[i] >= 0) map.pairs.emplace_back(i, column_of_row[i]);
    map.kappa = kappa;
    map.verification =
        verify_correspondence(source, target, map.pairs, kappa,
                              {source_count, target_count, target_radius}, params.verification);
    const bool improved = round == 0 || map.verification.score > best.verification.score;
    if (improved) best = map;
    if (!improved && round > 1) break;
    if (round == params.rounds) break;  // no next round to prepare

    // The next round's anchors: this map's inliers, with kappa re-estimated from them.
    std::vector<std::pair<int, int>> inliers = verified_pairs(map.pairs, map.verification);
    if (inliers.size() < seed.size()) break;
    const double quantile =
        source.sample_boundary_distances.empty() ? 0.5 : params.scan_scale_quantile;
    if (const double fitted = robust_scale_factor(gs, gt, inliers, quantile); fitted > 0)
      kappa = fitted;
    anchors = std::move(inliers);
    truncation = params.cost_truncation * diameter;
  }
  return best;
}

}  // namespace isopart
