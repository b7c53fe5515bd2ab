#include "hit_page.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace isopart {

PageMesh page_mesh(const Mesh& mesh, int max_faces) {
  PageMesh page{display_mesh(mesh, max_faces), {}, mesh.vertex_count(), mesh.face_count()};
  page.file_vertex_ids.reserve(page.mesh.source_vertex.size());
  for (const int v : page.mesh.source_vertex)
    page.file_vertex_ids.push_back(mesh.file_vertex_id(v));
  return page;
}

Eigen::Matrix3d fitted_rotation(const Mesh& scan_mesh, const Mesh& stored,
                                const std::vector<int>& vertex_image) {
  std::vector<int> mapped;
  for (int v = 0; v < scan_mesh.vertex_count() && v < static_cast<int>(vertex_image.size()); ++v)
    if (vertex_image[v] >= 0 && vertex_image[v] < stored.vertex_count()) mapped.push_back(v);
  if (mapped.size() < 3) return Eigen::Matrix3d::Identity();
  Eigen::Matrix3Xd from(3, mapped.size()), to(3, mapped.size());
  for (std::size_t i = 0; i < mapped.size(); ++i) {
    from.col(static_cast<Eigen::Index>(i)) = scan_mesh.positions[mapped[i]];
    to.col(static_cast<Eigen::Index>(i)) = stored.positions[vertex_image[mapped[i]]];
  }
  const Eigen::Matrix4d similarity = Eigen::umeyama(from, to, true);
  const Eigen::Matrix3d scaled_rotation = similarity.topLeftCorner<3, 3>();
  const double scale = std::cbrt(scaled_rotation.determinant());
  if (!std::isfinite(scale) || scale <= 0) return Eigen::Matrix3d::Identity();
  return scaled_rotation / scale;
}

PageHit correspondence_hit(const ShapeDescriptor& scan_shape, const PageMesh& scan,
                           const Mesh& scan_mesh, const Mesh& stored,
                           const ShapeDescriptor& stored_shape,
                           const std::vector<int>& vertex_image, const SampleCorrespondence& sparse,
                           int max_faces) {
  PageHit hit;
  hit.mesh = page_mesh(stored, max_faces);
  const ColorField field = color_field(stored);
  hit.colors.reserve(hit.mesh.mesh.positions.size());
  for (const int v : hit.mesh.mesh.source_vertex)
    hit.colors.push_back(field.at(stored.positions[v]));

  hit.scan_colors.reserve(scan.mesh.source_vertex.size());
  for (const int v : scan.mesh.source_vertex) {
    const int u = v < static_cast<int>(vertex_image.size()) ? vertex_image[v] : -1;
    hit.scan_colors.push_back(u >= 0 && u < stored.vertex_count() ? field.at(stored.positions[u])
                                                                  : no_image_color);
  }
  hit.scan_turn = fitted_rotation(scan_mesh, stored, vertex_image);

  int number = 1;
  for (const auto& [s, t] : sparse)
    hit.markers.push_back({number++, scan_shape.sample_positions[s],
                           stored_shape.sample_positions[t], scan_shape.sample_file_vertex_ids[s],
                           stored_shape.sample_file_vertex_ids[t]});
  return hit;
}

std::vector<LegendEntry> correspondence_legend() {
  return {{LegendEntry::Swatch::position_field,
           "where a point lies on the hit: red grows along x, green along y, blue along z of the "
           "hit's bounding box; every scan vertex takes the colour of its image under the "
           "per-vertex map"},
          {LegendEntry::Swatch::no_image,
           "a scan vertex with no image (farther than twice the sampling radius from every "
           "matched sample)"},
          {LegendEntry::Swatch::marker,
           "numbered dots: the extremity pairs the search matched first; a number marks a scan "
           "point and the hit point it is sent to (point at a number for its file vertex)"},
          {LegendEntry::Swatch::scale_bar,
           "a length in each mesh's own units; the scan's also at the hit's scale (divided by "
           "kappa)"},
          {LegendEntry::Swatch::none,
           "the scan is turned to the hit's orientation (the rotation that best fits its vertices "
           "to their images); turning one view turns the other"}};
}

}  // namespace isopart
