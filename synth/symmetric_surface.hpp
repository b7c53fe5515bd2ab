// A closed triangle mesh of a mirror-symmetric creature surface whose connectivity is
// exactly symmetric: the half x >= 0 is meshed (marching tetrahedra, then CGAL isotropic
// remeshing projected onto the implicit surface) and mirrored, its border on the plane
// x = 0 shared by both halves. So every vertex has an exact mirror vertex.
#pragma once

#include <vector>

#include "creature_field.hpp"
#include "mesh.hpp"

namespace isopart::synth {

struct SymmetricMeshingParams {
  int target_vertices = 5000;  // of the whole closed mesh, roughly
  double cell_size = 0;        // marching grid spacing; 0: half the thinnest radius
  int remeshing_iterations = 6;
};

struct SymmetricSurface {
  Mesh mesh;                // closed, outward oriented
  std::vector<int> mirror;  // mirror[v] = the vertex at v's reflection (v on the midplane)
};

// Throws std::runtime_error if the result is not a closed manifold (e.g. the grid is too
// coarse for the thinnest limb).
SymmetricSurface mesh_symmetric_surface(const CreatureField& field,
                                        const SymmetricMeshingParams& params);

}  // namespace isopart::synth
