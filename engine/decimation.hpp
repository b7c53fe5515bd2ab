// A coarser copy of a mesh made of a subset of its vertices (none moved), for computing
// intrinsic quantities on meshes finer than the descriptor needs.
#pragma once

#include <optional>
#include <vector>

#include "mesh.hpp"

namespace isopart {

struct DecimatedMesh {
  Mesh mesh;                     // oriented manifold, one connected component
  std::vector<int> fine_vertex;  // fine_vertex[v] = the input mesh's vertex that v is
};

// About `vertex_budget` vertices by edge collapses onto existing vertices, cleaned as a
// loaded file is (mesh_from_soup), and kept only if it is the same surface, coarser: the
// same Euler characteristic and at least 97% of the area. meshoptimizer's quadric-error
// collapses (meshopt_simplify) first: fast, but unchecked against the link condition, so
// they can leave a two-triangle flap (dropped), a non-manifold edge (split by the
// cleaning), a zero-area triangle on a plane (dropped, opening a hole) or a handle. When
// that result is refused, CGAL's checked collapses (shortest edge first). Empty when both
// are refused; a mesh within the budget comes back whole.
std::optional<DecimatedMesh> decimated(const Mesh& mesh, int vertex_budget);

}  // namespace isopart
