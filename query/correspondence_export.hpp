// Colored PLY pairs that show a dense correspondence in any mesh viewer: corresponding
// points share a color on the two meshes.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mesh.hpp"
#include "shape_descriptor.hpp"

namespace isopart {

// Distinct colors, evenly spread in hue (golden-angle steps).
std::vector<std::array<unsigned char, 3>> correspondence_palette(int count);

// Colors every vertex of `mesh` with the color of the nearest matched sample among
// `sample_positions` (pair p gets palette[p]); vertices farther than `reach` from every
// matched sample stay grey.
std::vector<std::array<unsigned char, 3>> color_by_nearest_sample(
    const Mesh& mesh, const std::vector<Eigen::Vector3d>& sample_positions, double reach);

// A file name made of `name` alone: letters, digits, '-', '_' and inner '.' kept, every
// other byte (path separators, control characters, spaces) replaced by '_', no leading
// dot, at most 100 bytes; never empty. The result is never a path.
std::string safe_file_stem(std::string_view name);

// Writes DIR/STEM_query.ply and DIR/STEM_target.ply for pairs (query sample, target sample),
// STEM made safe with safe_file_stem; each file written whole or not at all, never through a
// symbolic link (a link planted in the folder would write outside it: engine/whole_file.hpp).
void export_correspondence(const std::string& directory, const std::string& stem, const Mesh& query,
                           const ShapeDescriptor& query_shape, const Mesh& target,
                           const ShapeDescriptor& target_shape,
                           const std::vector<std::pair<int, int>>& pairs, double kappa);

// The per-vertex map as plain text: line f = the target file vertex of source file vertex f,
// -1 for none (vertex_map.hpp's file_vertex_map).
std::string vertex_map_text(const std::vector<int>& file_map);

// Writes DIR/STEM_vertex_map.txt (vertex_map_text), STEM made safe as export_correspondence
// makes it; written whole or not at all, never through a symbolic link.
void export_vertex_map(const std::string& directory, const std::string& stem,
                       const std::vector<int>& file_map);

}  // namespace isopart
