// One query against a store: a prepared scan (scan_preparation.hpp), every stored shape ranked
// (ranking.hpp), match the R survivors with dense maps from stored data only, and re-rank
// those by D̂_iso and their local area and chord balance (QueryHit::stage2_score).
#pragma once

#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hit_confidence.hpp"
#include "hit_order.hpp"
#include "match.hpp"
#include "mesh_io.hpp"
#include "ranking.hpp"
#include "scan_preparation.hpp"
#include "signature_ranking.hpp"
#include "stage2_scoring.hpp"
#include "store.hpp"

namespace isopart {

struct QueryParams {
  MatchParams match;  // M, N, K, measure, dense radius factor
  int top = 10;
  // R: the stage-1 survivors stage 2 matches and re-ranks.
  int survivors = 20;
  std::optional<std::string> label;  // only shapes with this label
  double max_distortion = std::numeric_limits<double>::infinity();
  int threads = 1;  // ranking scan and stage-2 workers, at most max_worker_threads()
  bool exhaustive = false;
  // What picks the R survivors: the pair signature (isopart), or the paper's least D_iso.
  SurvivorSelection survivors_by = SurvivorSelection::both;
  Stage2Scoring scoring;  // the weights of the stage-2 score and the re-rank
};

struct QueryHit {
  std::string name;
  std::string label;
  std::string source_path;
  double search_distortion = 0;  // D_iso^(1) or D_iso^(2) of `best`, the search measure
  // Its pair signature's distance to the scan's (signature_ranking.hpp), the stage-1 score
  // when survivors are picked by signature; NaN otherwise.
  double signature_distance = std::numeric_limits<double>::quiet_NaN();
  SparseMap best;    // the ranking's best map (query sample -> stored sample)
  double kappa = 0;  // eq. 6 on `best`, or on the refined choice
  // One of the R survivors (mark_survivors), which stage 2 matches; `match` and the figures
  // below are filled for matched hits only.
  bool matched = false;
  MatchResult match;
  // Stage-2 score, lower is better (stage2_scoring.hpp): s2 of the paper's dense map, or
  // for the first Stage2Scoring::rerank_count the re-rank's s with `match`'s refined map.
  // Eq. 7 alone separated shapes better than any verification score, which saturates on
  // near-duplicates (docs/experiments/2026-12-14-stage2-ranks-by-eq7.md). isopart ranks by
  // it and reports `match`'s map; under the paper's rule (and --no-verify) it is eq. 7 of
  // `match`'s map.
  double stage2_score = 0;
  // The tier and score that placed the hit in the list and their terms (hit_order.hpp),
  // filled by match_survivors: order_score(ordering) is non-decreasing down the list.
  HitOrdering ordering;
  // The probability that the hit is of the scan's class and the terms it is computed from
  // (hit_confidence.hpp), filled by match_survivors for the matched hits under isopart's rule;
  // empty for hits of stage 1 only and under the paper's rule (and --no-verify).
  std::optional<double> confidence;
  std::optional<ConfidenceEvidence> confidence_evidence;
  StoredShape shape;
  double match_seconds = 0;
};

struct QueryTimings {
  double preparation = 0;   // load (of a file) + sample the scan
  double ranking_read = 0;  // extremity blocks from the database
  double ranking_search = 0;
  double stage2 = 0;  // scoring, matching and re-ranking the survivors
};

struct QueryResult {
  LoadedMesh scan;
  ShapeDescriptor scan_shape;
  // Matched first (by their stage-2 score), then the others (by the stage-1 score: the
  // signature distance, or D_iso under the paper's stage 1).
  std::vector<QueryHit> hits;
  RankingStats ranking_stats;
  int stored_shapes = 0;
  int survivors_matched = 0;  // stage-1 survivors stage 2 matched (R, or fewer shapes)
  QueryTimings timings;
};

// Throws std::runtime_error for an empty database (naming it).
QueryResult run_query(Store& store, PreparedScan scan, const QueryParams& params);

// The same for a mesh file, prepared with the store's indexing_params once the store is
// known to hold shapes: throws MeshError for a bad file and std::invalid_argument for a
// scan too small for M samples (prepare_scan), the messages naming the file.
QueryResult run_query(Store& store, const std::string& scan_path, const QueryParams& params);

// The number of shapes stored; throws std::runtime_error naming the database when none.
int require_stored_shapes(Store& store);

// The stage-1 parameters of a query (run_query's and a sharded query's). Stage 1 keeps
// max(top, R) shapes (stage_one_kept): the R survivors stage 2 matches, even when fewer are
// reported.
RankingParams ranking_params(const QueryParams& params);
int stage_one_kept(const QueryParams& params);

// Stage 1's hit for a ranked shape: its name, label, least distortion and map, and kappa
// (eq. 6) on that map; not yet a survivor.
QueryHit stage_one_hit(const RankedShape& ranked, const ExtremityBlock& block,
                       const Eigen::MatrixXd& query_geodesics);

// The scan's pair signature when params.survivors_by ranks by it; empty under the paper's
// stage 1, which does not use it.
std::vector<float> scan_pair_signature(const ShapeDescriptor& scan, const QueryParams& params);

// Stage 1's candidates among `blocks` (the scan's signature given): the
// stage_one_kept(params) best by signature distance and (or) by least distortion, as
// params.survivors_by asks, each shape once with both scores where it has them (unordered).
// Any subset of the blocks' candidates merged with stage_one_order gives the same hits as
// the candidates of all blocks (a sharded query merges its ranks' this way).
std::vector<QueryHit> stage_one_candidates(const Eigen::MatrixXd& query_geodesics,
                                           std::span<const float> scan_signature,
                                           const std::vector<ExtremityBlock>& blocks,
                                           const QueryParams& params, RankingStats* stats);

// Stage 1's hits from candidates (unique names): the first stage_one_kept(params) in
// the order params.survivors_by defines (SurvivorSelection).
std::vector<QueryHit> stage_one_order(std::vector<QueryHit> candidates, const QueryParams& params);

// Stage 1's hits, in rank order, cut to stage_one_kept, the first R marked `matched`:
// the survivors whose stored records stage 2 needs.
void mark_survivors(std::vector<QueryHit>& hits, const QueryParams& params);

// A survivor's stored record, read by name; throws std::runtime_error when it is gone.
StoredShape survivor_record(Store& store, const std::string& name);
// The record given to its survivor (QueryHit::shape, QueryHit::source_path).
void attach_record(QueryHit& hit, StoredShape record);

// Stage 2 as run_query runs it, for hits gathered elsewhere (a sharded query): the hits
// with `matched` set, which come first and carry their stored `shape`, are scored on
// params.threads workers and re-ranked by their stage-2 score (stable); the list is cut to
// params.top; the matched hits kept get isopart's map (under the paper's rule and
// --no-verify the map comes first, its D̂_iso being the score). Returns how many survivors
// were scored (QueryResult::survivors_matched). Under isopart's rule the matched hits kept
// get their confidence (hit_confidence.hpp), which weighs the stored label counts.
int match_survivors(std::vector<QueryHit>& hits, const ShapeDescriptor& scan_shape,
                    const QueryParams& params, const LabelCounts& stored_labels);

// The descriptor parameters the store's shapes were indexed with, so that a scan is
// sampled the same way; defaults for an empty store. Throws std::runtime_error naming the
// database, its parameter sets and the cure when its shapes were described with more than
// one set (mixed_parameter_sets_problem): their scores cannot be compared.
DescriptorParams indexing_params(Store& store);

}  // namespace isopart
