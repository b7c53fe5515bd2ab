// A shape's intrinsic left-right mirror map over every vertex, from a few symmetric
// landmark pairs (a, b): the mirror image of vertex v is the vertex u whose geodesic
// distances to the landmarks are v's with each landmark swapped for its partner,
//   mirror(v) = argmin_u  sum_l (g(u, l) - g(v, sigma(l)))^2,
// sigma swapping the two landmarks of a pair (a landmark on the symmetry plane is its own
// partner). For a ground truth of flips on real meshes, whose files carry no mirror map.
#pragma once

#include <utility>
#include <vector>

#include "geodesics.hpp"
#include "mesh.hpp"

namespace isopart {

// Internal vertex ids in and out. The minimisation is local: vertices are visited in
// order of distance from the nearest landmark, each one's search starting from the images
// of its visited neighbours and of the partner of its nearest landmark, and descending
// over the edge graph to a local minimum. Throws std::invalid_argument for no pairs or a
// vertex out of range.
std::vector<int> mirror_from_landmarks(const Mesh& mesh, const GeodesicSolver& solver,
                                       const std::vector<std::pair<int, int>>& landmark_pairs);

}  // namespace isopart
