#include "input_report.hpp"

#include <algorithm>

namespace isopart_cli {

nlohmann::json input_json(const isopart::InputChanges& changes) {
  const isopart::LoadReport& r = changes.load;
  return {{"file_vertices", r.file_vertices},
          {"file_faces", r.file_faces},
          {"vertices", changes.kept_vertices},
          {"faces", changes.kept_faces},
          {"components", r.components},
          {"dropped_pieces", r.dropped_piece_vertices},
          {"split_vertices", r.split_vertices},
          {"merged_vertices", r.merged_vertices},
          {"dropped_piece_faces", r.dropped_piece_faces},
          {"removed_faces", std::max(0, r.dropped_faces - r.dropped_piece_faces)},
          {"triangulated_polygons", r.triangulated_polygons},
          {"decimated_to", changes.decimated() ? nlohmann::json(changes.measured_vertices)
                                               : nlohmann::json(nullptr)},
          {"notch_faces", changes.notch_faces},
          {"changes", isopart::input_changes_text(changes)}};
}

}  // namespace isopart_cli
