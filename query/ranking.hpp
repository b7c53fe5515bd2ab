// The ranking scan (stage 1; paper §4, docs/ARCHITECTURE.md): every stored shape scored by
// the least distortion of a map from the query's first M samples into its N extremities.
// The bounded scan shares the k-th best score found so far across shapes and threads, so a
// shape that cannot enter the top k is abandoned early; the exhaustive scan scores every map.
#pragma once

#include <atomic>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "combinatorial_search.hpp"
#include "match.hpp"
#include "stored_shape.hpp"

namespace isopart {

// A bound shared with scans running elsewhere (other processes scanning other shards for
// the same query): the scan abandons shapes worse than `outside`, and publishes its own
// k-th best score to `own` whenever that tightens. Both start at +infinity.
struct ExternalBound {
  std::atomic<double> outside{std::numeric_limits<double>::infinity()};
  std::atomic<double> own{std::numeric_limits<double>::infinity()};
};

struct RankingParams {
  int extremities = MatchParams{}.target_extremities;  // N (at most what each shape stores)
  DistortionMeasure measure = DistortionMeasure::scale_invariant;
  int top = 10;  // hits wanted
  double max_distortion = std::numeric_limits<double>::infinity();
  // Workers, clamped to [1, max_worker_threads()] (engine/worker_threads.hpp).
  int threads = 1;
  bool exhaustive = false;  // brute force every map of every shape, no shared bound
  // Optional (bounded scan only): a scan over other shapes whose k-th best also bounds
  // this one. Hits are then this scan's own top k among shapes that could still enter the
  // combined top k; merged with the other scans' hits they give the combined top k.
  ExternalBound* external = nullptr;
};

struct RankedShape {
  int block = 0;   // index into the blocks given
  SparseMap best;  // the shape's least distorted map
};

struct RankingStats {
  long long complete_maps_scored = 0;
  long long partial_maps_visited = 0;
  int shapes_scanned = 0;
  int shapes_abandoned = 0;  // proven unable to enter the top k
};

// The rank order of stage-1 hits: lower distortion first, ties by name (a sharded query
// merges its ranks' hits by it).
bool ranks_before(double distortion_a, const std::string& name_a, double distortion_b,
                  const std::string& name_b);

// Hits in rank order (ranks_before), at most params.top of them, none worse than
// params.max_distortion. Shapes with fewer than M samples are skipped. The bounded and the
// exhaustive scan return identical hits.
std::vector<RankedShape> rank_shapes(const Eigen::MatrixXd& query_geodesics,
                                     const std::vector<ExtremityBlock>& blocks,
                                     const RankingParams& params, RankingStats* stats = nullptr);

}  // namespace isopart
