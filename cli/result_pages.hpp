// `--html FILE`: the HTML views of a query's matched hits and of one match (view/).
#pragma once

#include <string>
#include <vector>

#include "match.hpp"
#include "mesh_io.hpp"
#include "query_run.hpp"

namespace isopart_cli {

// The first `max_hits` matched hits of `result` beside the scan. A hit whose stored file
// cannot be read any more is left out with one line on stderr; returns how many were.
// `scan_label`, when known (a benchmark's query), is the scan's class: each hit is then
// said right or wrong by its label.
int write_query_page(const isopart::QueryResult& result, const std::string& scan_path,
                     const std::string& html_path, int max_hits = 1 << 30,
                     const std::string& scan_label = "");

struct MatchPageInput {
  std::string source_path, target_path;
  const isopart::Mesh& source;
  const isopart::ShapeDescriptor& source_shape;
  const isopart::Mesh& target;
  const isopart::ShapeDescriptor& target_shape;
  const isopart::MatchResult& result;
  const std::vector<int>& vertex_image;  // per source vertex, internal ids (vertex_map.hpp)
  double d_iso = 0;
  double d_grd_dense = -1;  // < 0: no ground truth given
};

void write_match_page(const MatchPageInput& input, const std::string& html_path);

}  // namespace isopart_cli
