// One query against a store: prepare the scan (load, samples), rank every stored shape
// (ranking.hpp), refine the top R with dense matching from stored data only, and re-rank
// those by D̂_iso.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "match.hpp"
#include "mesh_io.hpp"
#include "ranking.hpp"
#include "store.hpp"

namespace isopart {

struct QueryParams {
  MatchParams match;  // M, N, K, measure, dense radius factor
  int top = 10;
  int refine = 5;                    // R
  std::optional<std::string> label;  // only shapes with this label
  double max_score = std::numeric_limits<double>::infinity();
  int threads = 1;
  bool exhaustive = false;
};

struct QueryHit {
  std::string name;
  std::string label;
  std::string source_path;
  double d_iso1 = 0;  // ranking score (the search measure's value)
  SparseMap best;     // the ranking's best map (query sample -> stored sample)
  double kappa = 0;   // eq. 6 on `best`, or on the refined choice
  // Filled for refined hits.
  bool refined = false;
  MatchResult match;
  StoredShape shape;
  double refine_seconds = 0;
};

struct QueryTimings {
  double preparation = 0;   // load + sample the scan
  double ranking_read = 0;  // extremity blocks from the database
  double ranking_search = 0;
  double refinement = 0;
};

struct QueryResult {
  LoadedMesh scan;
  ShapeDescriptor scan_shape;
  std::vector<QueryHit> hits;  // refined first (by D̂_iso), then the others (by score)
  RankingStats ranking_stats;
  int stored_shapes = 0;
  QueryTimings timings;
};

// Throws MeshError for a bad scan, std::runtime_error for a scan too small for M samples
// or an empty database (messages name the file).
QueryResult run_query(Store& store, const std::string& scan_path, const QueryParams& params);

// The descriptor parameters the store's shapes were indexed with (the most common set),
// so that a scan is sampled the same way; defaults for an empty store.
DescriptorParams indexing_params(Store& store);

}  // namespace isopart
