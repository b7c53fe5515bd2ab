#include "input_changes.hpp"

#include <algorithm>
#include <vector>

namespace isopart {

namespace {

std::string counted(int count, const char* singular, const char* plural) {
  return std::to_string(count) + " " + (count == 1 ? singular : plural);
}

}  // namespace

bool InputChanges::changed() const {
  return load.components > 1 || load.dropped_vertices > 0 || load.dropped_faces > 0 ||
         load.split_vertices > 0 || load.merged_vertices > 0 || load.triangulated_polygons > 0 ||
         decimated() || notch_faces > 0;
}

InputChanges input_changes(const LoadedMesh& loaded, int measured_vertices, int notch_faces) {
  return {loaded.report, loaded.mesh.vertex_count(), loaded.mesh.face_count(), measured_vertices,
          notch_faces};
}

std::string input_changes_text(const InputChanges& c) {
  const LoadReport& r = c.load;
  if (!c.changed())
    return "kept as given (" + counted(c.kept_vertices, "vertex", "vertices") + ", " +
           counted(c.kept_faces, "face", "faces") + ")";
  std::vector<std::string> parts;
  if (r.components > 1) {
    const auto& pieces = r.dropped_piece_vertices;
    std::string sizes;
    const std::size_t listed = std::min<std::size_t>(pieces.size(), 5);
    for (std::size_t p = 0; p < listed; ++p) sizes += (p ? ", " : "") + std::to_string(pieces[p]);
    if (pieces.size() > listed) sizes += ", ...";
    parts.push_back(std::to_string(r.components) + " pieces, kept the largest (" +
                    std::to_string(c.kept_vertices) + " of " +
                    counted(r.file_vertices, "vertex", "vertices") + "; dropped " +
                    counted(static_cast<int>(pieces.size()), "piece", "pieces") + " of " + sizes +
                    " vertices)");
  } else if (r.dropped_vertices > r.merged_vertices) {
    parts.push_back(counted(r.dropped_vertices - r.merged_vertices, "vertex", "vertices") +
                    " in no face dropped");
  }
  if (r.split_vertices > 0)
    parts.push_back(counted(r.split_vertices, "vertex", "vertices") + " split");
  if (r.merged_vertices > 0)
    parts.push_back(counted(r.merged_vertices, "vertex", "vertices") + " merged");
  const int removed_faces = r.dropped_faces - r.dropped_piece_faces;
  if (removed_faces > 0)
    parts.push_back(counted(removed_faces, "face", "faces") + " removed (degenerate or repeated)");
  if (r.triangulated_polygons > 0)
    parts.push_back(counted(r.triangulated_polygons, "polygon", "polygons") + " triangulated");
  if (c.decimated())
    parts.push_back("geodesics on a copy decimated to " +
                    counted(c.measured_vertices, "vertex", "vertices"));
  if (c.notch_faces > 0)
    parts.push_back("paths measured with " + counted(c.notch_faces, "face", "faces") +
                    " closing boundary notches");
  std::string text;
  for (const std::string& part : parts) text += (text.empty() ? "" : "; ") + part;
  return text;
}

}  // namespace isopart
