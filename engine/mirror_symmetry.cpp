#include "mirror_symmetry.hpp"

#include "combinatorial_search.hpp"
#include "dense_matching.hpp"
#include "orientation.hpp"

namespace isopart {

MirrorSelfMap mirror_self_map(const ShapeDescriptor& shape) {
  // Self-maps of the first 5 samples into the first 16 (a mirror image of an early
  // sample may come late in the sequence), densified; the least distorted reversing one.
  constexpr int sources = 5, candidates = 24;
  const int targets = std::min(16, shape.samples.size());
  MirrorSelfMap best;
  if (targets < sources) return best;
  SearchProblem problem;
  problem.source_geodesics = shape.samples.geodesics.topLeftCorner(sources, sources);
  problem.target_geodesics = shape.samples.geodesics.topLeftCorner(targets, targets);
  problem.k = candidates;
  const double radius = shape.dense_radius();
  for (const SparseMap& map : k_best_maps_branch_and_bound(problem)) {
    std::vector<std::pair<int, int>> trusted;
    for (int i = 0; i < sources; ++i) trusted.emplace_back(i, map.target_of[i]);
    const DenseMatch dense = dense_match(shape, shape, trusted, 1.0, radius);
    const double orientation = orientation_consistency(shape, shape, dense.pairs);
    if (orientation >= 0) continue;  // the identity and other preserving self-maps
    if (!best.mirror_of.empty() && dense.dhat_iso >= best.dhat_iso) continue;
    best.mirror_of.assign(dense.source_dense_samples, -1);
    for (const auto& [j, mirror] : dense.pairs) best.mirror_of[j] = mirror;
    best.dhat_iso = dense.dhat_iso;
    best.orientation = orientation;
  }
  return best;
}

}  // namespace isopart
