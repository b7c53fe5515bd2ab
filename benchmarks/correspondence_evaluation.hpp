// Correspondence accuracy on a collection with ground truth (§7): which pairs are
// matched, their ground truth, and D_grd (eq. 8) of a match's sparse and dense maps with
// left/right flips told apart through the target's mirror map (a result is a flip when
// the mirrored ground truth fits it better than the ground truth).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "collection_reader.hpp"
#include "geodesics.hpp"
#include "match.hpp"

namespace isopart::bench {

enum class PairType { partial, complete, hybrid };
std::string to_string(PairType type);  // "partial", "complete", "hybrid"

struct CorrespondencePair {
  const ManifestEntry* source = nullptr;
  const ManifestEntry* target = nullptr;
  PairType type = PairType::partial;
};

struct PairPlanOptions {
  int max_partials = -1;                  // -1: all
  int max_complete_pairs = -1;            // -1: all
  int max_complete_pairs_per_class = -1;  // -1: all
  bool hybrids = false;                   // first poses of classes of one family (no ground truth)
};

// Partial -> a stored complete of its class in another pose than its source that its
// ground truth holds for (truth_targets), else its source itself; no pair when neither
// (a crop of an unrelated model of the class has no truth). Each complete pose -> the
// next pose of its class among those sharing its vertex ids; optional hybrid pairs.
// Deterministic order.
std::vector<CorrespondencePair> plan_correspondence_pairs(const Manifest& manifest,
                                                          const PairPlanOptions& options);

struct PairTruth {
  std::vector<int> truth;     // source file vertex -> target file vertex; empty: unknown
  std::vector<int> mirrored;  // the same through the target's mirror map; empty: unknown
};

// From the partial's ground-truth file, or the identity between completes of one class
// with equal vertex counts (shared connectivity); none for hybrids.
PairTruth pair_truth(const synth::Collection& collection, const CorrespondencePair& pair,
                     int source_vertex_count, int target_vertex_count);

// A map is right when its D_grd is at most this and it is not a flip.
inline constexpr double right_map_d_grd = 0.1;

struct MatchEvaluation {
  double search_distortion = 0;  // of the chosen sparse map, in the search measure
  double dhat_iso = 0;           // of the chosen dense map (eq. 7)
  double kappa = 0, kappa_true = 0;
  int dense_size = 0;
  double seconds_combinatorial = 0, seconds_dense = 0;
  // NaN when the truth (or its mirror) is unknown.
  double d_grd_sparse = NAN, d_grd_sparse_mirrored = NAN;
  double d_grd_dense = NAN, d_grd_dense_mirrored = NAN;
  double best_candidate_d_grd_sparse = NAN;  // least sparse D_grd among the K candidates
  bool right_candidate_exists = false;       // a sparse candidate is right (not a flip)
  double verification = 0;                   // score of the chosen map
  std::vector<double> dense_errors;          // eq. 8 terms of the dense map
  // The dense map extended to every source vertex (vertex_map.hpp), scored per vertex
  // (evaluation.hpp): mean error x 100 / sqrt(area) and the fraction within 0.1; NaN
  // without a truth or a source mesh.
  double vertex_error_x100 = NAN, vertex_within_0_1 = NAN;
  // Fraction of the vertices with a truth within each of vertex_curve_thresholds(); empty
  // without a truth.
  std::vector<double> vertex_curve;
  double seconds_vertex_map = 0;  // the extension and its scoring

  bool has_truth() const { return !std::isnan(d_grd_dense); }
  bool flip_known() const { return !std::isnan(d_grd_dense_mirrored); }
  bool sparse_flip() const { return d_grd_sparse_mirrored < d_grd_sparse; }
  bool dense_flip() const { return d_grd_dense_mirrored < d_grd_dense; }
  bool dense_right() const { return d_grd_dense <= right_map_d_grd && !dense_flip(); }
};

MatchEvaluation evaluate_match(const MatchResult& result, const ShapeDescriptor& source,
                               const ShapeDescriptor& target, const Mesh& target_mesh,
                               const GeodesicSolver& target_solver, const PairTruth& truth);

// The per-vertex error curve's thresholds: e = 0, 0.01, ..., 0.25 (geodesic / sqrt(area)).
std::vector<double> vertex_curve_thresholds();

// Fills e's per-vertex figures: the chosen dense map extended to every vertex of
// `source_mesh` (of `source_file_vertices` file vertices), scored against truth.truth.
void evaluate_vertex_map(const MatchResult& result, const Mesh& source_mesh,
                         int source_file_vertices, const ShapeDescriptor& source,
                         const Mesh& target_mesh, const ShapeDescriptor& target,
                         const PairTruth& truth, MatchEvaluation& e);

}  // namespace isopart::bench
