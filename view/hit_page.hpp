// The page's pieces from the matcher's results: display meshes with file vertex ids, and
// one hit's colours and markers from its dense and sparse maps.
#pragma once

#include "html_page.hpp"
#include "match.hpp"
#include "shape_descriptor.hpp"

namespace isopart {

// A page stays a few MB: meshes above this many faces are decimated for display.
inline constexpr int page_display_faces = 20000;

PageMesh page_mesh(const Mesh& mesh, int max_faces = page_display_faces);

// The stored shape coloured by its position field; the scan coloured by the colours its
// dense samples are mapped to (`dense`: scan sample -> stored sample); the sparse pairs
// numbered from 1. Facts and title are the caller's.
PageHit correspondence_hit(const ShapeDescriptor& scan_shape, const PageMesh& scan,
                           const Mesh& scan_mesh, const Mesh& stored,
                           const ShapeDescriptor& stored_shape, const SampleCorrespondence& dense,
                           const SampleCorrespondence& sparse, int max_faces = page_display_faces);

}  // namespace isopart
