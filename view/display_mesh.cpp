#include "display_mesh.hpp"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Edge_length_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Midpoint_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

namespace isopart {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;

DisplayMesh as_is(const Mesh& mesh) {
  DisplayMesh out{mesh.positions, mesh.triangles, {}};
  out.source_vertex.resize(mesh.positions.size());
  for (int v = 0; v < mesh.vertex_count(); ++v) out.source_vertex[v] = v;
  return out;
}

}  // namespace

DisplayMesh display_mesh(const Mesh& mesh, int max_faces) {
  if (mesh.face_count() <= max_faces) return as_is(mesh);
  SurfaceMesh surface;
  for (const Eigen::Vector3d& p : mesh.positions) surface.add_vertex({p.x(), p.y(), p.z()});
  for (const auto& t : mesh.triangles)
    surface.add_face(SurfaceMesh::Vertex_index(t[0]), SurfaceMesh::Vertex_index(t[1]),
                     SurfaceMesh::Vertex_index(t[2]));
  // About 3/2 edges per face on a closed or nearly closed triangle mesh.
  namespace SMS = CGAL::Surface_mesh_simplification;
  SMS::Count_stop_predicate<SurfaceMesh> stop(static_cast<std::size_t>(max_faces) * 3 / 2);
  // Shortest edge first, collapsed to its midpoint: for display only, where it looks as
  // good as Lindstrom-Turk's and is about 4 times faster (1.6 s against 7.2 s for a
  // 100k-face mesh to 20k on this machine).
  SMS::edge_collapse(surface, stop,
                     CGAL::parameters::get_cost(SMS::Edge_length_cost<SurfaceMesh>())
                         .get_placement(SMS::Midpoint_placement<SurfaceMesh>()));

  // Without garbage collection the surviving vertex indices are the full mesh's.
  DisplayMesh out;
  std::vector<int> display_of(mesh.positions.size(), -1);
  for (const SurfaceMesh::Vertex_index v : surface.vertices()) {
    display_of[v.idx()] = static_cast<int>(out.positions.size());
    const auto& p = surface.point(v);
    out.positions.emplace_back(p.x(), p.y(), p.z());
    out.source_vertex.push_back(static_cast<int>(v.idx()));
  }
  for (const SurfaceMesh::Face_index f : surface.faces()) {
    std::array<int, 3> triangle{};
    int corner = 0;
    for (const SurfaceMesh::Vertex_index v : vertices_around_face(surface.halfedge(f), surface))
      if (corner < 3) triangle[corner++] = display_of[v.idx()];
    if (corner == 3) out.triangles.push_back(triangle);
  }
  return out;
}

}  // namespace isopart
