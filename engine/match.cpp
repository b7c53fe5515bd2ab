#include "match.hpp"

#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "dense_matching.hpp"
#include "mirror_symmetry.hpp"
#include "orientation.hpp"
#include "stopwatch.hpp"

namespace isopart {

int target_extremities_for(int requested, bool paper_rule) {
  if (requested > 0) return requested;
  return paper_rule ? paper_target_extremities : MatchParams{}.target_extremities;
}
namespace {

int max_target_sample(const SampleCorrespondence& pairs) {
  int largest = -1;
  for (const auto& pair : pairs) largest = std::max(largest, pair.second);
  return largest;
}

}  // namespace

SampleCorrespondence sample_pairs(const SparseMap& map) {
  SampleCorrespondence pairs;
  for (int i = 0; i < static_cast<int>(map.target_of.size()); ++i)
    pairs.emplace_back(i, map.target_of[i]);
  return pairs;
}

std::vector<std::pair<int, int>> to_file_vertices(const SampleCorrespondence& pairs,
                                                  const ShapeDescriptor& source,
                                                  const ShapeDescriptor& target) {
  std::vector<std::pair<int, int>> file_pairs;
  for (const auto& [s, t] : pairs)
    file_pairs.emplace_back(source.sample_file_vertex_ids[s], target.sample_file_vertex_ids[t]);
  return file_pairs;
}

MatchResult match_shapes(const ShapeDescriptor& source, const ShapeDescriptor& target,
                         const MatchParams& params) {
  const int m = params.source_samples, n = params.target_extremities;
  if (source.samples.size() < m)
    throw std::invalid_argument("source has " + std::to_string(source.samples.size()) +
                                " samples, fewer than M = " + std::to_string(m));
  if (target.samples.size() < n)
    throw std::invalid_argument("target has " + std::to_string(target.samples.size()) +
                                " samples, fewer than N = " + std::to_string(n));

  MatchResult result;
  auto start = std::chrono::steady_clock::now();
  SearchProblem problem;
  problem.source_geodesics = source.samples.geodesics.topLeftCorner(m, m);
  problem.target_geodesics = target.samples.geodesics.topLeftCorner(n, n);
  problem.measure = params.measure;
  problem.k = params.candidates;
  result.candidates = k_best_maps_branch_and_bound(problem);
  result.seconds_combinatorial = seconds_since(start);

  start = std::chrono::steady_clock::now();
  const double radius = params.dense_radius_factor * std::sqrt(target.area / std::numbers::pi);
  const auto densify = [&](const SampleCorrespondence& trusted) {
    const int extent = std::max(n, max_target_sample(trusted) + 1);
    const double kappa = scale_factor(source.samples.geodesics, target.samples.geodesics, trusted);
    DenseMatch dense = dense_match(source, target, trusted, kappa, radius);
    result.kappas.push_back(kappa);
    result.orientations.push_back(orientation_consistency(source, target, dense.pairs));
    result.dense_maps.push_back({std::move(dense.pairs), dense.dhat_iso});
    return extent;
  };
  for (const SparseMap& candidate : result.candidates) densify(sample_pairs(candidate));

  const auto least_dhat = [&](bool preserving_only) {
    int best = -1;
    for (int c = 0; c < static_cast<int>(result.dense_maps.size()); ++c) {
      if (preserving_only && result.orientations[c] <= 0) continue;
      if (best < 0 || result.dense_maps[c].dhat_iso < result.dense_maps[best].dhat_iso) best = c;
    }
    return best;
  };
  result.chosen = least_dhat(false);  // eq. 7
  if (params.use_orientation) {
    if (result.orientations[result.chosen] <= 0) {
      // The least distorted result is mirrored: compose it with the target's mirror.
      const MirrorSelfMap mirror = mirror_self_map(target, params.dense_radius_factor);
      SampleCorrespondence composed = sample_pairs(result.candidates[result.chosen]);
      bool defined = !mirror.mirror_of.empty();
      for (auto& [s, t] : composed) {
        defined =
            defined && t < static_cast<int>(mirror.mirror_of.size()) && mirror.mirror_of[t] >= 0;
        if (defined) t = mirror.mirror_of[t];
      }
      if (defined) {
        result.mirrored_from = result.chosen;
        const int extent = densify(composed);
        SparseMap map;
        for (const auto& pair : composed) map.target_of.push_back(pair.second);
        map.distortion =
            distortion(params.measure, problem.source_geodesics,
                       target.samples.geodesics.topLeftCorner(extent, extent), composed);
        result.candidates.push_back(std::move(map));
      }
    }
    if (const int preserving = least_dhat(true); preserving >= 0) result.chosen = preserving;
  }
  result.seconds_dense = seconds_since(start);
  return result;
}

}  // namespace isopart
