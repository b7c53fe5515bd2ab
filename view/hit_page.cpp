#include "hit_page.hpp"

namespace isopart {

PageMesh page_mesh(const Mesh& mesh, int max_faces) {
  PageMesh page{display_mesh(mesh, max_faces), {}, mesh.vertex_count(), mesh.face_count()};
  page.file_vertex_ids.reserve(page.mesh.source_vertex.size());
  for (const int v : page.mesh.source_vertex)
    page.file_vertex_ids.push_back(mesh.file_vertex_id(v));
  return page;
}

PageHit correspondence_hit(const ShapeDescriptor& scan_shape, const PageMesh& scan,
                           const Mesh& scan_mesh, const Mesh& stored,
                           const ShapeDescriptor& stored_shape, const SampleCorrespondence& dense,
                           const SampleCorrespondence& sparse, int max_faces) {
  PageHit hit;
  hit.mesh = page_mesh(stored, max_faces);
  const ColorField field = color_field(stored);
  hit.colors.reserve(hit.mesh.mesh.positions.size());
  for (const int v : hit.mesh.mesh.source_vertex)
    hit.colors.push_back(field.at(stored.positions[v]));

  // Scan samples in the dense map carry the colour of the stored point they are sent to.
  std::vector<Eigen::Vector3d> mapped_positions;
  std::vector<Rgb> mapped_colors;
  for (const auto& [s, t] : dense) {
    mapped_positions.push_back(scan_shape.sample_positions[s]);
    mapped_colors.push_back(field.at(stored_shape.sample_positions[t]));
  }
  std::vector<Eigen::Vector3d> scan_points;
  scan_points.reserve(scan.mesh.source_vertex.size());
  for (const int v : scan.mesh.source_vertex) scan_points.push_back(scan_mesh.positions[v]);
  hit.scan_colors =
      carried_colors(scan_points, mapped_positions, mapped_colors, 0.5 * scan_shape.dense_radius());

  int number = 1;
  for (const auto& [s, t] : sparse)
    hit.markers.push_back({number++, scan_shape.sample_positions[s],
                           stored_shape.sample_positions[t], scan_shape.sample_file_vertex_ids[s],
                           stored_shape.sample_file_vertex_ids[t]});
  return hit;
}

}  // namespace isopart
