// Where a scan ends: its boundary (edges with one face: plane cuts, holes, the silhouette
// of a range scan) and how far each sample lies from it. A sample near the boundary may
// stand for a cut, not for an extremity of the whole shape; a sample far from it vouches
// for the surface around it, up to that distance.
#pragma once

#include <limits>
#include <vector>

#include "mesh.hpp"

namespace isopart {

// Vertices on at least one boundary edge, ascending.
std::vector<int> boundary_vertices(const Mesh& mesh);

// Euclidean distance (a lower bound of the geodesic one) from each given vertex to the
// nearest of `boundary` (boundary_vertices(mesh)); +infinity for every vertex of a closed
// mesh.
std::vector<double> boundary_distances(const Mesh& mesh, const std::vector<int>& boundary,
                                       const std::vector<int>& vertices);

}  // namespace isopart
