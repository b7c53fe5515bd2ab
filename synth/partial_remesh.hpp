// Remeshing a partial scan so its connectivity differs from its source, keeping ground
// truth: each new vertex maps to the nearest vertex of the input face closest to it.
#pragma once

#include <vector>

#include "mesh.hpp"

namespace isopart::synth {

struct RemeshedPiece {
  Mesh mesh;
  std::vector<int> nearest_input_vertex;  // new vertex -> vertex of the input piece
};

// CGAL isotropic remeshing (border edges may be split or collapsed but stay on the
// border), then closest-point lookup on the input in an AABB tree.
RemeshedPiece remesh_piece(const Mesh& piece, double target_edge_length, int iterations);

double mean_edge_length(const Mesh& mesh);

}  // namespace isopart::synth
