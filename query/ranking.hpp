// The ranking scan (DESIGN.md step 6): every stored shape scored by the least distortion
// of a map from the query's first M samples into its N extremities. The bounded scan
// shares the k-th best score found so far across shapes and threads, so a shape that
// cannot enter the top k is abandoned early; the exhaustive scan scores every map.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "combinatorial_search.hpp"
#include "match.hpp"
#include "stored_shape.hpp"

namespace isopart {

struct RankingParams {
  int extremities = MatchParams{}.target_extremities;  // N (at most what each shape stores)
  DistortionMeasure measure = DistortionMeasure::scale_invariant;
  int top = 10;  // hits wanted
  double max_score = std::numeric_limits<double>::infinity();
  int threads = 1;
  bool exhaustive = false;  // brute force every map of every shape, no shared bound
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

// Hits in rank order (distortion, then name), at most params.top of them, none worse than
// params.max_score. Shapes with fewer than M samples are skipped. The bounded and the
// exhaustive scan return identical hits.
std::vector<RankedShape> rank_shapes(const Eigen::MatrixXd& query_geodesics,
                                     const std::vector<ExtremityBlock>& blocks,
                                     const RankingParams& params, RankingStats* stats = nullptr);

}  // namespace isopart
