#include "mirror_symmetry.hpp"

#include <cmath>

#include "combinatorial_search.hpp"
#include "dense_matching.hpp"
#include "distortion.hpp"
#include "orientation.hpp"

namespace isopart {

std::vector<const MirrorSelfMap*> SelfSymmetries::reversing() const {
  std::vector<const MirrorSelfMap*> maps;
  for (const MirrorSelfMap* map : {&left_right, &front_back})
    if (!map->mirror_of.empty()) maps.push_back(map);
  return maps;
}

namespace {

std::vector<std::pair<int, int>> self_pairs(const std::vector<int>& map) {
  std::vector<std::pair<int, int>> pairs;
  for (int j = 0; j < static_cast<int>(map.size()); ++j)
    if (map[j] >= 0) pairs.emplace_back(j, map[j]);
  return pairs;
}

// Each dense sample's twin (SelfSymmetries::front_back): among the dense samples at least
// `moved` away, the one whose geodesics to the anchors differ least from its own, when the
// mean difference is below `tolerance`; else the sample itself.
std::vector<int> twins(const ShapeDescriptor& shape, int anchors, int dense, double moved,
                       double tolerance) {
  const Eigen::MatrixXd& g = shape.samples.geodesics;
  std::vector<int> twin(dense);
  for (int t = 0; t < dense; ++t) {
    twin[t] = t;
    double best = tolerance * anchors;
    for (int u = 0; u < dense; ++u) {
      if (g(t, u) < moved) continue;
      double difference = 0;
      for (int a = 0; a < anchors && difference < best; ++a)
        difference += std::abs(g(u, a) - g(t, a));
      if (difference < best) {
        best = difference;
        twin[t] = u;
      }
    }
  }
  return twin;
}

}  // namespace

SelfSymmetries self_symmetries(const ShapeDescriptor& shape) {
  // The left-right mirror: self-maps of the first 5 samples into the first 16 (a mirror
  // image of an early sample may come late in the sequence), densified; the least
  // distorted reversing one. (The front-back mirror fixes the extremities: its sparse map
  // is the identity, which densifies to the identity, so it is found from twins instead.)
  constexpr int sources = 5, candidates = 24;
  const int targets = std::min(stored_extremity_count, shape.samples.size());
  SelfSymmetries symmetries;
  if (targets < sources) return symmetries;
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
    MirrorSelfMap& slot = symmetries.left_right;
    if (!slot.mirror_of.empty() && dense.dhat_iso >= slot.dhat_iso) continue;
    slot.mirror_of.assign(dense.source_dense_samples, -1);
    for (const auto& [j, image] : dense.pairs) slot.mirror_of[j] = image;
    slot.dhat_iso = dense.dhat_iso;
    slot.orientation = orientation;
  }
  // The front-back mirror: twins across the body, which must reverse orientation. A twin
  // lies at least one dense radius away and its anchor distances differ by at most one
  // radius on average, so that thicker limbs get twins too, not the torso alone; bounds
  // of 0.75-1.25 r scored alike (docs/experiments/2026-12-15-front-back-mirror-twins.md).
  const int dense = shape.samples.prefix_with_radius(radius);
  MirrorSelfMap& front_back = symmetries.front_back;
  front_back.mirror_of = twins(shape, sources, dense, radius, radius);
  std::vector<std::pair<int, int>> moved;
  for (int t = 0; t < dense; ++t)
    if (front_back.mirror_of[t] != t) moved.emplace_back(t, front_back.mirror_of[t]);
  front_back.orientation = orientation_consistency(shape, shape, moved);
  front_back.dhat_iso =
      dense_distortion(shape.samples.geodesics, shape.samples.geodesics,
                       self_pairs(front_back.mirror_of), 1.0, shape.samples.max_geodesic);
  if (moved.size() < 3 || front_back.orientation >= 0) front_back = {};
  return symmetries;
}

MirrorSelfMap mirror_self_map(const ShapeDescriptor& shape) {
  return self_symmetries(shape).left_right;
}

}  // namespace isopart
