// Selections of faces: the connected, manifold piece of a selection that contains an
// anchor vertex, and the submesh a selection spans (with the original vertex ids).
#pragma once

#include <vector>

#include "mesh.hpp"
#include "mesh_adjacency.hpp"

namespace isopart::synth {

// Drops selected faces until every vertex's selected faces form one fan (a manifold
// piece), then keeps only the edge-connected piece containing `anchor_vertex`. All
// false when no selected face touches the anchor.
std::vector<bool> manifold_piece(const Mesh& mesh, const MeshAdjacency& adjacency,
                                 std::vector<bool> selected, int anchor_vertex);

double selected_area(const Mesh& mesh, const std::vector<bool>& selected);

struct Submesh {
  Mesh mesh;
  std::vector<int> original_vertex;  // submesh vertex -> vertex of the mesh it was cut from
};

// The selected faces with their vertices renumbered in increasing original order.
Submesh extract_submesh(const Mesh& mesh, const std::vector<bool>& selected);

}  // namespace isopart::synth
