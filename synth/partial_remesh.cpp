// Isotropic remeshing and nearest-vertex ground truth through an AABB tree.
#include "partial_remesh.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>

#include "surface_mesh_conversion.hpp"

namespace isopart::synth {

RemeshedPiece remesh_piece(const Mesh& piece, double target_edge_length, int iterations) {
  const SurfaceMesh input = to_surface_mesh(piece);
  SurfaceMesh remeshed = input;
  CGAL::Polygon_mesh_processing::isotropic_remeshing(
      faces(remeshed), target_edge_length, remeshed,
      CGAL::parameters::number_of_iterations(iterations));
  remeshed.collect_garbage();

  using Primitive = CGAL::AABB_face_graph_triangle_primitive<SurfaceMesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  Tree tree(faces(input).first, faces(input).second, input);
  tree.accelerate_distance_queries();

  RemeshedPiece result;
  result.mesh = from_surface_mesh(remeshed);
  result.nearest_input_vertex.reserve(result.mesh.vertex_count());
  for (const auto& p : result.mesh.positions) {
    const Kernel::Point_3 query(p.x(), p.y(), p.z());
    const auto [closest, face] = tree.closest_point_and_primitive(query);
    int nearest = -1;
    double nearest_distance = 0;
    for (const auto v : CGAL::vertices_around_face(input.halfedge(face), input)) {
      const double d = CGAL::squared_distance(input.point(v), closest);
      if (nearest < 0 || d < nearest_distance) {
        nearest = static_cast<int>(v.idx());
        nearest_distance = d;
      }
    }
    result.nearest_input_vertex.push_back(nearest);
  }
  return result;
}

double mean_edge_length(const Mesh& mesh) {
  double sum = 0;
  for (const auto& t : mesh.triangles)
    for (int i = 0; i < 3; ++i)
      sum += (mesh.positions[t[i]] - mesh.positions[t[(i + 1) % 3]]).norm();
  return mesh.triangles.empty() ? 0 : sum / (3.0 * mesh.face_count());
}

}  // namespace isopart::synth
