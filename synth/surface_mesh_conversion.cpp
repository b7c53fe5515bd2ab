// Mesh <-> Surface_mesh, face by face (add_face refuses what is not a manifold).
#include "surface_mesh_conversion.hpp"

#include <stdexcept>
#include <vector>

namespace isopart::synth {

SurfaceMesh to_surface_mesh(const Mesh& mesh) {
  SurfaceMesh surface;
  surface.reserve(mesh.vertex_count(), 3 * mesh.face_count() / 2, mesh.face_count());
  std::vector<SurfaceMesh::Vertex_index> vertex;
  vertex.reserve(mesh.positions.size());
  for (const auto& p : mesh.positions) vertex.push_back(surface.add_vertex({p.x(), p.y(), p.z()}));
  for (const auto& t : mesh.triangles)
    if (surface.add_face(vertex[t[0]], vertex[t[1]], vertex[t[2]]) == SurfaceMesh::null_face())
      throw std::runtime_error("triangles are not an oriented 2-manifold");
  return surface;
}

Mesh from_surface_mesh(const SurfaceMesh& surface) {
  Mesh mesh;
  std::vector<int> index(surface.number_of_vertices() + surface.number_of_removed_vertices(), -1);
  for (const auto v : surface.vertices()) {
    index[v.idx()] = mesh.vertex_count();
    const auto& p = surface.point(v);
    mesh.positions.emplace_back(p.x(), p.y(), p.z());
  }
  for (const auto f : surface.faces()) {
    std::array<int, 3> triangle{};
    int corner = 0;
    for (const auto v : CGAL::vertices_around_face(surface.halfedge(f), surface)) {
      if (corner == 3) throw std::runtime_error("face with more than three corners");
      triangle[corner++] = index[v.idx()];
    }
    if (corner != 3) throw std::runtime_error("face with fewer than three corners");
    mesh.triangles.push_back(triangle);
  }
  return mesh;
}

}  // namespace isopart::synth
