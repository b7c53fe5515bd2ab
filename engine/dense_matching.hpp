// Dense correspondence from a trusted sparse map (§5): both shapes brought to one scale
// by kappa, dense sample sets of radius r (target) and kappa r (source), costs
// c_ij = d_iso^(2)(ŝ_i, t̂_j) against the trusted pairs, exact rectangular assignment.
#pragma once

#include <utility>
#include <vector>

#include "shape_descriptor.hpp"

namespace isopart {

struct DenseMatch {
  std::vector<std::pair<int, int>> pairs;  // (source sample, target sample)
  double dhat_iso = 0;                     // eq. 7
  int source_dense_samples = 0;
  int target_dense_samples = 0;
};

// `trusted` holds (source sample, target sample) pairs, e.g. a sparse map.
DenseMatch dense_match(const ShapeDescriptor& source, const ShapeDescriptor& target,
                       const std::vector<std::pair<int, int>>& trusted, double kappa,
                       double target_radius);

}  // namespace isopart
