// Combinatorial matching (§4): the K least distorted injective maps from M source
// samples to N target samples, by brute force (the reference) and by branch and bound
// (identical result, much faster).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <utility>
#include <vector>

#include "distortion.hpp"

namespace isopart {

struct SparseMap {
  std::vector<int> target_of;  // target_of[i] = target sample matched to source sample i
  double distortion = 0;       // D_iso^(1) (eq. 1) or D_iso^(2) (eq. 4)

  bool operator==(const SparseMap&) const = default;  // exact: the searches are bit-identical
};

// Strict total order used by both searches: distortion, then target_of lexicographically.
bool better_map(const SparseMap& a, const SparseMap& b);

struct SearchProblem {
  Eigen::MatrixXd source_geodesics;  // M x M
  Eigen::MatrixXd target_geodesics;  // N x N
  DistortionMeasure measure = DistortionMeasure::scale_invariant;
  int k = 5;
  // Maps whose distortion exceeds this are not wanted (a bound shared across a
  // collection); they may be dropped early.
  double worst_wanted = std::numeric_limits<double>::infinity();
};

struct SearchStats {
  long long complete_maps_scored = 0;
  long long partial_maps_visited = 0;
};

// All M! C(N, M) maps scored; the K best returned, best first.
std::vector<SparseMap> k_best_maps_brute_force(const SearchProblem& problem,
                                               SearchStats* stats = nullptr);

// Scratch memory of the branch and bound, kept from one search to the next: a ranking
// scan runs one search per stored shape, and reusing these saves their allocation. What
// they hold between searches does not change any result.
struct SearchBuffers {
  std::vector<double> target_units, source_units, ratio_tables, triple_bounds, first_bound,
      partials;
  std::vector<char> ratio_rows_ready, triple_rows_ready, used;
  std::vector<std::pair<double, int>> children;
  std::vector<int> target_of;
};

// Depth-first over source samples; every term of eq. 2 (and eq. 5) is >= 0, so the
// terms among assigned samples bound any completion from below.
std::vector<SparseMap> k_best_maps_branch_and_bound(const SearchProblem& problem,
                                                    SearchStats* stats = nullptr);
std::vector<SparseMap> k_best_maps_branch_and_bound(const SearchProblem& problem,
                                                    SearchBuffers& buffers,
                                                    SearchStats* stats = nullptr);

}  // namespace isopart
