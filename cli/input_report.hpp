// What became of an input mesh (engine/input_changes.hpp) as JSON fields, the same for
// `index`, `query` and `match`.
#pragma once

#include <nlohmann/json.hpp>

#include "input_changes.hpp"

namespace isopart_cli {

// {"file_vertices", "file_faces", "vertices", "faces", "components", "dropped_pieces" (vertex
// counts, largest first), "dropped_piece_faces", "split_vertices", "merged_vertices",
// "removed_faces" (degenerate or repeated),
// "triangulated_polygons", "decimated_to" (vertices, or null), "changes" (the line printed)}.
nlohmann::json input_json(const isopart::InputChanges& changes);

}  // namespace isopart_cli
