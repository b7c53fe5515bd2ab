#include "match.hpp"

#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "dense_matching.hpp"

namespace isopart {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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
  for (const SparseMap& candidate : result.candidates) {
    const SampleCorrespondence trusted = sample_pairs(candidate);
    const double kappa = scale_factor(problem.source_geodesics, problem.target_geodesics, trusted);
    DenseMatch dense = dense_match(source, target, trusted, kappa, radius);
    result.kappas.push_back(kappa);
    result.dense_maps.push_back({std::move(dense.pairs), dense.dhat_iso});
  }
  for (int c = 1; c < static_cast<int>(result.dense_maps.size()); ++c)  // eq. 7
    if (result.dense_maps[c].dhat_iso < result.dense_maps[result.chosen].dhat_iso) result.chosen = c;
  result.seconds_dense = seconds_since(start);
  return result;
}

}  // namespace isopart
