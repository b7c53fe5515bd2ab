// Conversion between isopart::Mesh and CGAL::Surface_mesh (the form CGAL's remeshing,
// self-intersection and AABB code work on). Vertex and face order are kept.
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include "mesh.hpp"

namespace isopart::synth {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;

// Throws std::runtime_error when the triangles are not an oriented 2-manifold.
SurfaceMesh to_surface_mesh(const Mesh& mesh);

// Vertices and faces in index order; the garbage of removed elements is skipped.
Mesh from_surface_mesh(const SurfaceMesh& surface);

}  // namespace isopart::synth
