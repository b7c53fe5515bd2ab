// `isopart bench`: one run over a labelled collection (made from a preset, or read from a
// folder) that builds or reuses its index, runs every partial scan as a query, matches
// the correspondence pairs with both search measures, and times the stages. The figures
// it returns are what bench_report.hpp writes out.
#pragma once

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bench_presets.hpp"
#include "confidence_calibration.hpp"
#include "correspondence_evaluation.hpp"
#include "folder_queries.hpp"
#include "query_run.hpp"
#include "retrieval_metrics.hpp"

namespace isopart::bench {

struct BenchOptions {
  std::filesystem::path collection;  // empty: generate the preset's into out/collection
  std::filesystem::path out;         // the report folder
  std::filesystem::path database;    // empty: out/index.db
  // With a collection: cut these queries from its meshes into out/collection first
  // (`isopart synth --from-folder`) and benchmark that.
  std::optional<synth::FolderQueryOptions> folder_queries;
  std::string preset = "small";
  unsigned seed = 0;                        // of the preset's collection; 0: the preset's own
  MatchParams match;                        // M, N, K, dense radius; the measure is the retrieval's
  int survivors = QueryParams{}.survivors;  // R: stage-1 survivors matched per query
  int threads = 1;                          // indexing and correspondence workers
  bool force_index = false;
  std::vector<int> speed_probe_vertices;  // empty: the preset's
  // Also run the paper's pipeline (paper_match_params, same M, R and measure) on every
  // query and pair, reported beside isopart's.
  bool compare_paper = true;
  // What picks isopart's survivors (the paper's pipeline always picks by distortion).
  SurvivorSelection survivors_by = SurvivorSelection::both;
  // (stage, done, total): called as work finishes.
  std::function<void(const std::string&, int, int)> progress;
};

struct QueryOutcome {
  std::string name, label;
  std::string scan;             // "plane_cut" or "range_scan" (the manifest's kind of partial)
  int stage1_rank = -1;         // 0-based rank of the first relevant shape by the stage-1 score
  std::string source;           // the shape it was cut from
  bool source_stored = false;   // an instance query (else a class query)
  int stage1_source_rank = -1;  // 0-based rank of the source by the stage-1 score; -1: none
  std::vector<std::string> ranked_names, ranked_labels;  // every stored shape, rank order
  int relevant_total = 0;                                // stored shapes of the label
  double seconds = 0;                                    // the whole query
  QueryTimings timings;
  double kappa = 0, kappa_true = 0;      // of the top hit
  std::optional<double> top_confidence;  // of the top hit (hit_confidence.hpp); empty: none
  RankedRelevance relevance() const;
};

// Retrieval as a user of a model collection asks it, per group of queries. Instance
// queries are cut from a stored shape: is that very shape the first hit, in the top 10,
// among the R stage-1 survivors? Class queries are cut from a shape that is not stored
// (held out, or an unstored pose): is the first hit of its class, is the class among the
// survivors?
struct InstanceClassRow {
  std::string group;  // "plane cuts", "range scans", "all partials", or a class
  int instance_queries = 0, instance_first = 0, instance_top10 = 0, instance_survivor = 0;
  int class_queries = 0, class_first = 0, class_survivor = 0;
};

// How well the top hit's confidence tells a right class from a wrong one, per group of
// queries whose top hit has a confidence.
struct ConfidenceRow {
  std::string group;  // "plane cuts", "range scans", "all partials"
  int queries = 0;    // with a confidence
  int right = 0;      // whose top hit has the query's class
  double auc = NAN;   // roc_auc of the top hits' confidences
  std::vector<ReliabilityBin> bins;
};

struct RetrievalReport {
  std::vector<QueryOutcome> queries;
  RetrievalScores overall;
  std::map<std::string, RetrievalScores> by_class;
};

struct PairRecord {
  std::string source, target, label;  // label of the source
  PairType type = PairType::partial;
  std::string scan;        // partials: "plane_cut" or "range_scan"
  MatchEvaluation d1, d2;  // with D_iso^(1) and D_iso^(2) as the search measure
  MatchEvaluation paper;   // the paper's pipeline (D_iso^(1)), when compared
};

// isopart's pipeline or the paper's on one group of queries and pairs (the yardstick's
// figures; docs/experiments/baseline.json).
struct PipelineFigures {
  int queries = 0;
  double nearest_neighbour = NAN, mean_average_precision = NAN;
  double stage1_recall = NAN;  // right class among the R stage-1 survivors
  int pairs = 0, with_truth = 0;
  int right_candidate = 0;  // a sparse candidate is right (D_grd <= 0.1, not a flip)
  int chosen_right = 0;     // the chosen dense map is right
  int flips_known = 0, dense_flips = 0;
  double kappa_error_median = NAN;
  // Means over the pairs with truth of the chosen map extended to every vertex: error
  // x 100 / sqrt(area) and fraction within 0.1 (evaluation.hpp's vertex_map_score).
  double vertex_error_x100 = NAN, vertex_within_0_1 = NAN;
  // The mean over the same pairs of their per-vertex error curves (vertex_curve_thresholds
  // in correspondence_evaluation.hpp); empty when no pair had one.
  std::vector<double> vertex_curve;
};

struct PipelineRow {
  std::string group;  // "plane cuts", "range scans", "complete pairs", "all partials"
  PipelineFigures isopart, paper;
};

// One row of the Table-1-style summary for one search measure.
struct MeasureSummary {
  int pairs = 0, with_truth = 0, flips_known = 0, sparse_flips = 0, dense_flips = 0;
  int dense_within_0_1 = 0;  // dense D_grd <= 0.1
  // Means over all pairs (D_grd over those with truth) ...
  double search_distortion = NAN, dhat_iso = NAN, sparse_d_grd = NAN, dense_d_grd = NAN;
  // ... and over those whose dense map is not a flip (the paper's Table 1 left flips out).
  int unflipped = 0;
  double search_distortion_unflipped = NAN, dhat_iso_unflipped = NAN;
  double sparse_d_grd_unflipped = NAN, dense_d_grd_unflipped = NAN;
  double kappa_error_median = NAN;  // |kappa / true - 1|
};

struct CorrespondenceRow {
  std::string group;  // a class, or "all"
  PairType type = PairType::partial;
  MeasureSummary d1, d2;
};

struct ErrorCurve {
  std::vector<double> thresholds;  // e = 0, 0.01, ..., 0.25
  struct Series {
    std::string name;
    int correspondences = 0;
    std::vector<double> fraction;  // of dense correspondences with geodesic error <= e
  };
  std::vector<Series> series;
};

struct CorrespondenceReport {
  std::vector<PairRecord> pairs;
  std::vector<CorrespondenceRow> rows;
  ErrorCurve error_curve;
};

struct SpeedProbe {
  int vertices = 0;
  double feature_selection = 0;  // describe_shape: geodesics + farthest-point sequence
  double combinatorial = 0, dense = 0;
  int dense_size = 0;
};

struct SpeedReport {
  // Indexing of this run.
  int shapes_indexed = 0, shapes_reused = 0;
  int shapes_removed = 0;  // stored by an earlier run, not in this collection
  double index_seconds = 0, index_describe_seconds = 0;  // wall; describe summed over files
  long long index_vertices = 0;
  // Queries (full ranking of every stored shape, the R survivors matched).
  double query_mean_vertices = 0;
  std::vector<double> query_seconds;
  QueryTimings query_stage_means;
  // Bounded against exhaustive ranking for top 10 and top all, summed over the first few
  // queries (exhaustive costs M!·C(N,M) maps per shape: 524,160 at N = 16).
  struct RankingComparison {
    int top = 0;
    int queries = 0;
    double bounded_seconds = 0, exhaustive_seconds = 0;
    long long bounded_maps = 0, exhaustive_maps = 0;  // complete maps scored
    long long bounded_partial_maps = 0;               // search-tree nodes visited
    bool identical = true;                            // same hits in the same order
  };
  std::vector<RankingComparison> ranking;
  // Match stages over the correspondence pairs (D_iso^(1) search).
  double combinatorial_mean = 0, dense_mean = 0, dense_size_mean = 0, pair_mean_vertices = 0;
  // The per-vertex map and its scoring, per pair (isopart's and the paper's maps), and in all.
  double vertex_map_mean = 0, vertex_map_total = 0;
  std::vector<SpeedProbe> probes;
};

struct BenchResults {
  std::string preset;  // empty when a collection was given
  unsigned seed = 0;   // the preset collection's seed; 0 when a collection was given
  std::filesystem::path collection, database;
  Manifest manifest;
  int stored_shapes = 0;
  MatchParams match;
  int survivors = 5, threads = 1;
  SurvivorSelection survivors_by = SurvivorSelection::both;
  DescriptorParams indexing;
  double total_seconds = 0;
  std::vector<std::string> failures;  // "PATH: reason" for queries and pairs left out
  RetrievalReport retrieval;
  RetrievalReport paper_retrieval;  // empty unless compare_paper
  CorrespondenceReport correspondence;
  std::vector<PipelineRow> pipelines;  // isopart beside the paper, per group
  std::vector<InstanceClassRow> instance_class, paper_instance_class;
  std::vector<ConfidenceRow> confidence;  // isopart's pipeline
  SpeedReport speed;
};

// The instance and class rows of one pipeline's queries: by kind of scan, then by class.
std::vector<InstanceClassRow> instance_class_rows(const std::vector<QueryOutcome>& queries,
                                                  int survivors);

// The confidence rows of one pipeline's queries, by kind of scan, then all partials; a
// group without a confidence is left out.
std::vector<ConfidenceRow> confidence_rows(const std::vector<QueryOutcome>& queries);

// The rows of the isopart-against-the-paper summary (exposed for tests).
std::vector<PipelineRow> compare_pipelines(const BenchResults& results);

// Throws std::runtime_error (collection unreadable, no complete shapes, every one failed
// to index) with a one-line message naming the path. A collection without partial scans
// gets no retrieval figures; bad files are listed in `failures` and the run goes on.
BenchResults run_bench(const BenchOptions& options);

// The summaries of the pair records (exposed for tests): one row per class and pair
// type, then "all" per pair type.
std::vector<CorrespondenceRow> summarize_pairs(const std::vector<PairRecord>& pairs);
ErrorCurve dense_error_curve(const std::vector<PairRecord>& pairs);

}  // namespace isopart::bench
