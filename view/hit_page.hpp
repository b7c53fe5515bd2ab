// The page's pieces from the matcher's results: display meshes with file vertex ids, and
// one hit's colours, markers and view turn from its per-vertex and sparse maps.
#pragma once

#include "html_page.hpp"
#include "match.hpp"
#include "shape_descriptor.hpp"

namespace isopart {

// A page stays a few MB: meshes above this many faces are decimated for display.
inline constexpr int page_display_faces = 20000;

// The colour of a scan vertex without an image.
inline constexpr Rgb no_image_color = {128, 128, 128};

PageMesh page_mesh(const Mesh& mesh, int max_faces = page_display_faces);

// The stored shape coloured by its position field; every scan vertex coloured by the field
// at its image under `vertex_image` (internal ids, vertex_map.hpp; -1: none, grey); the
// sparse pairs numbered from 1; the scan turned by the rotation of the similarity that best
// fits its mapped vertices to their images (Umeyama's least squares, identity when fewer
// than three are mapped). Facts, title and kappa are the caller's.
PageHit correspondence_hit(const ShapeDescriptor& scan_shape, const PageMesh& scan,
                           const Mesh& scan_mesh, const Mesh& stored,
                           const ShapeDescriptor& stored_shape,
                           const std::vector<int>& vertex_image, const SampleCorrespondence& sparse,
                           int max_faces = page_display_faces);

// The rotation of the least-squares similarity (rotation, uniform scale, translation) taking
// each scan vertex with an image to its image's position.
Eigen::Matrix3d fitted_rotation(const Mesh& scan_mesh, const Mesh& stored,
                                const std::vector<int>& vertex_image);

// What the colours, the grey, the numbered dots, the scale bars and the turned scan of a
// correspondence page mean.
std::vector<LegendEntry> correspondence_legend();

}  // namespace isopart
