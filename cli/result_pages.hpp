// `--html FILE`: the HTML views of a query's refined hits and of one match (view/).
#pragma once

#include <string>

#include "match.hpp"
#include "mesh_io.hpp"
#include "query_run.hpp"

namespace isopart_cli {

// The first `max_hits` refined hits of `result` beside the scan. A hit whose stored file
// cannot be read any more is left out with one line on stderr; returns how many were.
int write_query_page(const isopart::QueryResult& result, const std::string& scan_path,
                     const std::string& html_path, int max_hits = 1 << 30);

struct MatchPageInput {
  std::string source_path, target_path;
  const isopart::Mesh& source;
  const isopart::ShapeDescriptor& source_shape;
  const isopart::Mesh& target;
  const isopart::ShapeDescriptor& target_shape;
  const isopart::MatchResult& result;
  double d_iso = 0;
  double d_grd_dense = -1;  // < 0: no ground truth given
};

void write_match_page(const MatchPageInput& input, const std::string& html_path);

}  // namespace isopart_cli
