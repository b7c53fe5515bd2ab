// One query against a store: prepare the scan (load, samples), rank every stored shape
// (ranking.hpp), refine the top R with dense matching from stored data only, and re-rank
// those by D̂_iso and their local area and chord balance (QueryHit::stage2_score).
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
  // R: stage-1 survivors verified by stage 2 (refined and re-ranked by verification).
  int refine = 20;
  std::optional<std::string> label;  // only shapes with this label
  double max_score = std::numeric_limits<double>::infinity();
  int threads = 1;  // ranking scan and stage-2 workers
  bool exhaustive = false;
};

struct QueryHit {
  std::string name;
  std::string label;
  std::string source_path;
  double search_distortion = 0;  // stage-1 score: D_iso^(1) or D_iso^(2), the search measure
  SparseMap best;                // the ranking's best map (query sample -> stored sample)
  double kappa = 0;              // eq. 6 on `best`, or on the refined choice
  // Filled for refined hits.
  bool refined = false;
  MatchResult match;
  // Stage-2 score, lower is better: eq. 7 of the paper's dense map (K = 5, N = 10) times
  // exp(6 x its local area imbalance + 25 x its chord imbalance; area_balance.hpp,
  // chord_balance.hpp). Eq. 7 alone separated shapes better than any verification score,
  // which saturates on near-duplicates (docs/experiments/2026-12-14-stage2-ranks-by-eq7.md);
  // the imbalances add thickness relative to length, which eq. 7
  // hardly sees. isopart ranks by it and reports `match`'s map (the first 5 re-scored with
  // `match`'s refined maps, query_run.cpp); under the paper's rule
  // (and --no-verify) it is eq. 7 of `match`'s map.
  double stage2_score = 0;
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
  // Refined first (by verification score; by D̂_iso under the paper's rule), then the
  // others (by the stage-1 score).
  std::vector<QueryHit> hits;
  RankingStats ranking_stats;
  int stored_shapes = 0;
  int survivors_verified = 0;  // stage-1 survivors stage 2 matched (R, or fewer shapes)
  QueryTimings timings;
};

// Throws MeshError for a bad scan, std::runtime_error for a scan too small for M samples
// or an empty database (messages name the file).
QueryResult run_query(Store& store, const std::string& scan_path, const QueryParams& params);

// The stage-1 parameters of a query (run_query's and a sharded query's). Stage 1 keeps
// max(top, R) shapes: the R survivors stage 2 verifies, even when fewer are reported.
RankingParams ranking_params(const QueryParams& params);
int stage_one_survivors(const QueryParams& params);

// Stage 2 as run_query runs it, for hits gathered elsewhere (a sharded query): the hits
// with `refined` set, which come first and carry their stored `shape`, are scored on
// params.threads workers and re-ranked by their stage-2 score (stable); the list is cut to
// params.top; the refined hits kept get isopart's map (under the paper's rule and
// --no-verify the map comes first, its D̂_iso being the score). Returns how many survivors
// were scored (QueryResult::survivors_verified).
int refine_hits(std::vector<QueryHit>& hits, const ShapeDescriptor& scan_shape,
                const QueryParams& params);

// The descriptor parameters the store's shapes were indexed with (the most common set),
// so that a scan is sampled the same way; defaults for an empty store.
DescriptorParams indexing_params(Store& store);

}  // namespace isopart
