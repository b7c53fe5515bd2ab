// Meshes with known geometry, for tests against analytic truth and for benchmarks.
#pragma once

#include "mesh.hpp"

namespace isopart {

// Unit-radius icosphere: an icosahedron refined `subdivisions` times, projected to the
// sphere (10 * 4^s + 2 vertices).
Mesh icosphere(int subdivisions);

// Flat disc of the given radius in the z = 0 plane, triangulated in `rings` concentric
// rings of vertices (ring k has 6k vertices).
Mesh flat_disc(double radius, int rings);

// Splits every triangle into four at its edge midpoints (positions interpolated, not
// projected). File ids of the original vertices are kept; new ones get fresh numbers
// after the largest existing one.
Mesh midpoint_subdivision(const Mesh& mesh);

// Same mesh with vertices renumbered: new vertex i is old vertex order[i].
Mesh permuted_vertices(const Mesh& mesh, const std::vector<int>& order);

}  // namespace isopart
