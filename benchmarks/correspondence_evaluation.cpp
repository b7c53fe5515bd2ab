#include "correspondence_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "evaluation.hpp"
#include "stopwatch.hpp"
#include "vertex_map.hpp"

namespace isopart::bench {

std::string to_string(PairType type) {
  switch (type) {
    case PairType::partial:
      return "partial";
    case PairType::complete:
      return "complete";
    case PairType::hybrid:
      return "hybrid";
  }
  return "?";
}

namespace {

bool holds_for(const ManifestEntry& e, const std::string& name) {
  return !e.truth_targets || std::find(e.truth_targets->begin(), e.truth_targets->end(), name) !=
                                 e.truth_targets->end();
}

// The partial's target: another pose than its source that its truth holds for (the one
// after the source in pose order), else its source when stored; null when neither.
const ManifestEntry* partial_target(const ManifestEntry& e,
                                    const std::vector<const ManifestEntry*>& list) {
  std::vector<const ManifestEntry*> candidates;
  for (const ManifestEntry* c : list)
    if (holds_for(e, c->name)) candidates.push_back(c);
  if (candidates.empty()) return nullptr;
  std::size_t target = static_cast<std::size_t>(e.source_pose) % candidates.size();
  for (std::size_t i = 0; i < candidates.size(); ++i)
    if (candidates[i]->name == e.source) target = (i + 1) % candidates.size();  // another pose
  return candidates[target];
}

}  // namespace

std::vector<CorrespondencePair> plan_correspondence_pairs(const Manifest& manifest,
                                                          const PairPlanOptions& options) {
  std::map<std::string, std::vector<const ManifestEntry*>> completes;  // label -> by pose
  for (const auto& e : manifest.shapes)
    if (e.kind == "complete") completes[e.label].push_back(&e);
  for (auto& [label, list] : completes)
    std::stable_sort(list.begin(), list.end(),
                     [](const auto* a, const auto* b) { return a->pose < b->pose; });
  std::vector<CorrespondencePair> pairs;
  int partials = 0;
  for (const auto& e : manifest.shapes) {
    if (e.kind != "partial" || !completes.count(e.label)) continue;
    if (options.max_partials >= 0 && partials >= options.max_partials) break;
    if (const ManifestEntry* target = partial_target(e, completes[e.label])) {
      pairs.push_back({&e, target, PairType::partial});
      ++partials;
    }
  }
  int complete_pairs = 0;
  for (const auto& [label, all] : completes) {
    int class_pairs = 0;
    // Groups of completes sharing vertex ids: the whole class unless truth_targets split it.
    std::map<std::vector<std::string>, std::vector<const ManifestEntry*>> groups;
    for (const ManifestEntry* e : all)
      groups[e->truth_targets.value_or(std::vector<std::string>())].push_back(e);
    for (const auto& [shared, list] : groups) {
      if (list.size() < 2) continue;
      for (std::size_t i = 0; i < list.size(); ++i) {
        if (options.max_complete_pairs >= 0 && complete_pairs >= options.max_complete_pairs) break;
        if (options.max_complete_pairs_per_class >= 0 &&
            class_pairs >= options.max_complete_pairs_per_class)
          break;
        if (list.size() == 2 && i == 1) break;  // the only pair, once
        pairs.push_back({list[i], list[(i + 1) % list.size()], PairType::complete});
        ++complete_pairs;
        ++class_pairs;
      }
    }
  }
  if (options.hybrids)
    for (auto a = completes.begin(); a != completes.end(); ++a)
      for (auto b = std::next(a); b != completes.end(); ++b) {
        const ManifestEntry* first = a->second.front();
        const ManifestEntry* second = b->second.front();
        if (!first->family.empty() && first->family == second->family)
          pairs.push_back({first, second, PairType::hybrid});
      }
  return pairs;
}

PairTruth pair_truth(const synth::Collection& collection, const CorrespondencePair& pair,
                     int source_vertex_count, int target_vertex_count) {
  PairTruth result;
  if (pair.type == PairType::partial) {
    result.truth = read_ground_truth(collection.path_of(pair.source->ground_truth).string());
  } else if (pair.type == PairType::complete && source_vertex_count == target_vertex_count) {
    result.truth.resize(static_cast<std::size_t>(source_vertex_count));
    std::iota(result.truth.begin(), result.truth.end(), 0);  // shared connectivity
  }
  if (!result.truth.empty() && !pair.target->mirror.empty()) {
    const std::vector<int> mirror =
        read_ground_truth(collection.path_of(pair.target->mirror).string());
    for (const int t : result.truth)
      result.mirrored.push_back(t >= 0 && t < static_cast<int>(mirror.size()) ? mirror[t] : -1);
  }
  return result;
}

MatchEvaluation evaluate_match(const MatchResult& result, const ShapeDescriptor& source,
                               const ShapeDescriptor& target, const Mesh& target_mesh,
                               const GeodesicSolver& target_solver, const PairTruth& truth) {
  MatchEvaluation e;
  e.search_distortion = result.sparse().distortion;
  e.dhat_iso = result.dense().dhat_iso;
  e.verification = result.score();
  e.kappa = result.kappa();
  e.dense_size = static_cast<int>(result.dense().pairs.size());
  e.seconds_combinatorial = result.seconds_combinatorial;
  e.seconds_dense = result.seconds_dense;
  if (truth.truth.empty()) return e;
  const double max_geodesic = target.samples.max_geodesic;
  auto d_grd = [&](const SampleCorrespondence& pairs, const std::vector<int>& map) {
    return ground_truth_distortion(to_file_vertices(pairs, source, target), map, target_mesh,
                                   target_solver, max_geodesic);
  };
  e.d_grd_sparse = d_grd(sample_pairs(result.sparse()), truth.truth);
  e.dense_errors = ground_truth_errors(to_file_vertices(result.dense().pairs, source, target),
                                       truth.truth, target_mesh, target_solver, max_geodesic);
  if (!e.dense_errors.empty())
    e.d_grd_dense = std::accumulate(e.dense_errors.begin(), e.dense_errors.end(), 0.0) /
                    static_cast<double>(e.dense_errors.size());
  e.best_candidate_d_grd_sparse = e.d_grd_sparse;
  for (const MatchCandidate& candidate : result.candidates) {
    const SampleCorrespondence pairs = sample_pairs(candidate.sparse);
    const double error = d_grd(pairs, truth.truth);
    e.best_candidate_d_grd_sparse = std::min(e.best_candidate_d_grd_sparse, error);
    // Right: close to the truth and closer to it than to its mirror image.
    const bool right = error <= right_map_d_grd &&
                       (truth.mirrored.empty() || error <= d_grd(pairs, truth.mirrored));
    e.right_candidate_exists = e.right_candidate_exists || right;
  }
  if (!truth.mirrored.empty()) {
    e.d_grd_sparse_mirrored = d_grd(sample_pairs(result.sparse()), truth.mirrored);
    e.d_grd_dense_mirrored = d_grd(result.dense().pairs, truth.mirrored);
  }
  return e;
}

std::vector<double> vertex_curve_thresholds() {
  constexpr int steps = 25;
  constexpr double end = 0.25;
  std::vector<double> thresholds;
  for (int i = 0; i <= steps; ++i) thresholds.push_back(end * i / steps);
  return thresholds;
}

void evaluate_vertex_map(const MatchResult& result, const Mesh& source_mesh,
                         int source_file_vertices, const ShapeDescriptor& source,
                         const Mesh& target_mesh, const ShapeDescriptor& target,
                         const PairTruth& truth, MatchEvaluation& e) {
  if (truth.truth.empty() || source_mesh.vertex_count() == 0) return;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<int> image =
      vertex_map(source_mesh, source, target_mesh, target, result.dense().pairs, result.kappa());
  const VertexMapErrors errors =
      vertex_map_errors(file_vertex_map(image, source_mesh, source_file_vertices, target_mesh),
                        truth.truth, target_mesh);
  const VertexMapScore score = vertex_map_score(errors);
  e.vertex_error_x100 = score.mean_error_x100;
  e.vertex_within_0_1 = score.within_01;
  e.vertex_curve = fraction_within(errors, vertex_curve_thresholds());
  e.seconds_vertex_map = seconds_since(start);
}

}  // namespace isopart::bench
