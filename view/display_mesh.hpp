// A mesh for display only: decimated by CGAL's edge-collapse simplification when it has
// more faces than a page should carry, each kept vertex remembering the full mesh's vertex
// it was (for its colour and its file vertex id).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "mesh.hpp"

namespace isopart {

struct DisplayMesh {
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> source_vertex;  // internal vertex of the full mesh behind each one
};

// The mesh itself when it has at most max_faces faces; else edge collapses (shortest edge
// first, to its midpoint) until about max_faces remain.
DisplayMesh display_mesh(const Mesh& mesh, int max_faces);

}  // namespace isopart
