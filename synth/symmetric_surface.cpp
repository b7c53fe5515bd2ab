// Half-surface meshing, midplane clean-up and mirroring.
#include "symmetric_surface.hpp"

#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/boost/graph/Euler_operations.h>

#include <cmath>
#include <stdexcept>

#include "marching_tetrahedra.hpp"
#include "surface_mesh_conversion.hpp"

namespace isopart::synth {

namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Vertex = SurfaceMesh::Vertex_index;
using Halfedge = SurfaceMesh::Halfedge_index;

Kernel::Point_3 to_point(const Eigen::Vector3d& p) {
  return {p.x(), p.y(), p.z()};
}
Eigen::Vector3d to_vector(const Kernel::Point_3& p) {
  return {p.x(), p.y(), p.z()};
}

// An edge joining two midplane vertices that is not itself on the border would be shared
// by four faces once the half is mirrored: flip every such chord.
void flip_midplane_chords(SurfaceMesh& half) {
  for (int pass = 0; pass < 20; ++pass) {
    int remaining = 0;
    for (const auto e : half.edges()) {
      const Halfedge h = half.halfedge(e);
      if (half.is_border(e)) continue;
      if (!half.is_border(half.source(h)) || !half.is_border(half.target(h))) continue;
      const Vertex left = half.target(half.next(h));
      const Vertex right = half.target(half.next(half.opposite(h)));
      if (left == right || CGAL::halfedge(left, right, half).second ||
          (half.is_border(left) && half.is_border(right))) {
        ++remaining;
        continue;
      }
      CGAL::Euler::flip_edge(h, half);
    }
    if (remaining == 0) return;
  }
  throw std::runtime_error("symmetric meshing: cannot remove an edge across the midplane");
}

}  // namespace

SymmetricSurface mesh_symmetric_surface(const CreatureField& field,
                                        const SymmetricMeshingParams& params) {
  auto [lower, upper] = field.bounds();
  lower.x() = 0;
  const double cell = params.cell_size > 0 ? params.cell_size : field.thinnest_radius() / 2;
  const Mesh marched = marching_tetrahedra([&](const Eigen::Vector3d& p) { return field.value(p); },
                                           lower, upper, cell);
  SurfaceMesh half = to_surface_mesh(marched);

  const double area = 2 * PMP::area(half);
  // Equilateral triangles of side L: V = A / (sqrt(3)/2 L^2). CGAL's remeshing leaves
  // edges somewhat shorter than its target; 1.08 brings the count to the one asked for.
  const double edge_length = 1.08 * std::sqrt(2 * area / (std::sqrt(3.0) * params.target_vertices));
  PMP::isotropic_remeshing(faces(half), edge_length, half,
                           CGAL::parameters::number_of_iterations(params.remeshing_iterations)
                               .projection_functor([&](Vertex v) {
                                 return to_point(field.project(to_vector(half.point(v))));
                               }));
  flip_midplane_chords(half);
  half.collect_garbage();

  Mesh half_mesh = from_surface_mesh(half);
  std::vector<bool> on_midplane(half_mesh.vertex_count(), false);
  for (const auto v : half.vertices()) on_midplane[v.idx()] = half.is_border(v);

  SymmetricSurface result;
  Mesh& mesh = result.mesh;
  const int n = half_mesh.vertex_count();
  mesh.positions.resize(n);
  result.mirror.assign(n, -1);
  for (int v = 0; v < n; ++v) {
    Eigen::Vector3d p = field.project(half_mesh.positions[v]);
    if (on_midplane[v]) {
      p.x() = 0;
    } else if (p.x() <= 0) {
      throw std::runtime_error("symmetric meshing: an inner vertex reached the midplane");
    }
    mesh.positions[v] = p;
  }
  for (int v = 0; v < n; ++v) {
    if (on_midplane[v]) {
      result.mirror[v] = v;
      continue;
    }
    result.mirror[v] = mesh.vertex_count();
    result.mirror.push_back(v);
    mesh.positions.emplace_back(-mesh.positions[v].x(), mesh.positions[v].y(),
                                mesh.positions[v].z());
  }
  mesh.triangles = half_mesh.triangles;
  for (const auto& t : half_mesh.triangles)
    mesh.triangles.push_back({result.mirror[t[0]], result.mirror[t[2]], result.mirror[t[1]]});
  to_surface_mesh(mesh);  // throws unless the two halves form an oriented 2-manifold
  return result;
}

}  // namespace isopart::synth
