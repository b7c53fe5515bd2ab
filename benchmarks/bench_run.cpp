#include "bench_run.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <mutex>
#include <numeric>
#include <set>
#include <stdexcept>

#include "class_model.hpp"
#include "creature_catalog.hpp"
#include "index_run.hpp"
#include "mesh_io.hpp"
#include "ranking.hpp"
#include "stopwatch.hpp"
#include "store.hpp"
#include "summary_statistics.hpp"
#include "vertex_map.hpp"

namespace isopart::bench {

RankedRelevance QueryOutcome::relevance() const {
  RankedRelevance r;
  r.relevant_total = relevant_total;
  for (const std::string& l : ranked_labels) r.relevant.push_back(l == label);
  return r;
}

namespace {

// Queries whose ranking is also run exhaustively, for the bounded-vs-exhaustive ratio.
constexpr int ranking_comparison_queries = 3;

void report(const BenchOptions& options, const std::string& stage, int done, int total) {
  if (options.progress) options.progress(stage, done, total);
}

synth::Collection prepare_collection(const BenchOptions& options, BenchResults& results) {
  if (!options.collection.empty()) {
    results.preset.clear();
    results.seed = 0;
    if (!options.folder_queries) return synth::read_collection(options.collection);
    const std::filesystem::path folder = options.out / "collection";
    report(options, "queries cut from " + options.collection.string(), 0, 1);
    synth::generate_folder_queries(synth::read_collection(options.collection),
                                   *options.folder_queries, folder);
    report(options, "queries cut from " + options.collection.string(), 1, 1);
    return synth::read_collection(folder);
  }
  const BenchPreset preset = bench_preset(options.preset, options.seed);
  results.preset = preset.name;
  results.seed = preset.collection.seed;
  const std::filesystem::path folder = options.out / "collection";
  report(options, "synth " + preset.name, 0, 1);
  // Deterministic from the seed: regenerated files are byte-identical, so the index of an
  // earlier run is reused.
  synth::generate_collection(preset.collection, folder);
  report(options, "synth " + preset.name, 1, 1);
  return synth::read_collection(folder);
}

// Every complete shape of the collection into the store (incremental).
void index_collection(Store& store, const synth::Collection& collection,
                      const BenchOptions& options, SpeedReport& speed,
                      std::vector<std::string>& failures) {
  std::vector<IndexEntry> entries;
  for (const ManifestEntry& e : collection.manifest.shapes) {
    if (e.kind != "complete") continue;
    IndexEntry entry;
    entry.path = collection.path_of(e.file).string();
    entry.absolute_path = std::filesystem::absolute(entry.path).lexically_normal().string();
    entry.name = e.name;
    entry.label = e.label;
    entries.push_back(std::move(entry));
  }
  if (entries.empty())
    throw std::runtime_error(collection.root.string() + ": no complete shapes to index");
  // A store of an earlier run with another hold-out keeps shapes this collection holds out:
  // its queries would find their own models. The bench's own store drops them; a store
  // given by --database is not the bench's to change.
  std::set<std::string> collection_names;
  for (const IndexEntry& entry : entries) collection_names.insert(entry.name);
  std::vector<std::string> stale;
  for (const ShapeSummary& shape : store.list())
    if (!collection_names.contains(shape.name)) stale.push_back(shape.name);
  if (!stale.empty() && !options.database.empty())
    throw std::runtime_error(fmt::format(
        "{}: holds {} shapes the collection {} does not store (first: {}), which its queries "
        "could find; give a database of this collection alone",
        store.path(), stale.size(), collection.root.string(), stale.front()));
  if (!stale.empty()) store.remove(stale);
  speed.shapes_removed = static_cast<int>(stale.size());
  IndexOptions index_options;
  index_options.threads = options.threads;
  index_options.force = options.force_index;
  IndexCallbacks callbacks;
  callbacks.on_progress = [&](const IndexProgress& p) {
    report(options, "index", p.done, p.total);
  };
  const IndexSummary summary = index_entries(store, entries, index_options, callbacks);
  if (summary.failed == summary.total)
    throw std::runtime_error(store.path() + ": every shape of " + collection.root.string() +
                             " failed to index (first: " + summary.files.front().error + ")");
  for (const FileOutcome& file : summary.files)
    if (file.status == FileStatus::failed) failures.push_back("index " + file.error);
  speed.shapes_indexed = summary.indexed;
  speed.shapes_reused = summary.skipped;
  speed.index_seconds = summary.seconds;
  speed.index_describe_seconds = summary.stage_totals.describe;
  speed.index_vertices = summary.vertices_indexed;
}

RetrievalScores scores_of(const std::vector<QueryOutcome>& queries, const std::string* label) {
  std::vector<RankedRelevance> rankings;
  for (const QueryOutcome& q : queries)
    if (!label || q.label == *label) rankings.push_back(q.relevance());
  return mean_retrieval_scores(rankings);
}

// 0-based place in stage 1's order (QueryHit::ordering.stage1_rank: the survivors are its
// first R) of the first hit that `wanted` accepts; -1 when none is among the hits.
template <typename Wanted>
int stage1_rank_of(const std::vector<QueryHit>& hits, Wanted wanted) {
  int best = -1;
  for (const QueryHit& h : hits)
    if (wanted(h) && (best < 0 || h.ordering.stage1_rank < best)) best = h.ordering.stage1_rank;
  return best;
}

// The query parameters of a bench query: the full ranking of the store, the R survivors
// matched, one thread (the latency of one query on one core).
QueryParams bench_query_params(Store& store, const BenchOptions& options, const MatchParams& match,
                               SurvivorSelection survivors_by) {
  QueryParams params;
  params.match = match;
  params.survivors_by = survivors_by;
  params.top = store.shape_count();
  params.survivors = options.survivors;
  params.threads = 1;
  return params;
}

std::vector<const ManifestEntry*> partial_scans(const synth::Collection& collection) {
  std::vector<const ManifestEntry*> partials;
  for (const ManifestEntry& e : collection.manifest.shapes)
    if (e.kind == "partial") partials.push_back(&e);
  return partials;
}

// What the report keeps of one query: its ranking, stage-1 rank, scale and timings.
QueryOutcome query_outcome(const ManifestEntry& scan, const QueryResult& result, double seconds,
                           int relevant_total) {
  QueryOutcome outcome;
  outcome.seconds = seconds;
  outcome.name = scan.name;
  outcome.label = scan.label;
  outcome.scan = scan.scan;
  outcome.stage1_rank =
      stage1_rank_of(result.hits, [&](const QueryHit& h) { return h.label == scan.label; });
  outcome.source = scan.source;
  outcome.source_stored = scan.source_stored;
  outcome.stage1_source_rank =
      stage1_rank_of(result.hits, [&](const QueryHit& h) { return h.name == scan.source; });
  outcome.relevant_total = relevant_total;
  outcome.timings = result.timings;
  for (const QueryHit& hit : result.hits) {
    outcome.ranked_names.push_back(hit.name);
    outcome.ranked_labels.push_back(hit.label);
  }
  if (!result.hits.empty()) {
    outcome.kappa = result.hits.front().kappa;
    outcome.top_confidence = result.hits.front().confidence;
  }
  outcome.kappa_true = scan.scale;  // completes are stored at scale 1
  return outcome;
}

// One query's ranking scan run bounded and exhaustively on the same blocks, for each
// comparison (top 10, top all): maps scored, time, and whether the hits are the same.
void compare_rankings(const Eigen::MatrixXd& query_geodesics,
                      const std::vector<ExtremityBlock>& blocks, const MatchParams& match,
                      std::vector<SpeedReport::RankingComparison>& comparisons) {
  for (SpeedReport::RankingComparison& c : comparisons) {
    ++c.queries;
    RankingParams ranking;
    ranking.extremities = match.target_extremities;
    ranking.measure = match.measure;
    ranking.top = c.top;
    std::vector<RankedShape> hits[2];
    for (const bool exhaustive : {false, true}) {
      ranking.exhaustive = exhaustive;
      RankingStats stats;
      const auto ranking_start = std::chrono::steady_clock::now();
      hits[exhaustive] = rank_shapes(query_geodesics, blocks, ranking, &stats);
      (exhaustive ? c.exhaustive_seconds : c.bounded_seconds) += seconds_since(ranking_start);
      (exhaustive ? c.exhaustive_maps : c.bounded_maps) += stats.complete_maps_scored;
      if (!exhaustive) c.bounded_partial_maps += stats.partial_maps_visited;
    }
    c.identical = c.identical && hits[0].size() == hits[1].size() &&
                  std::equal(hits[0].begin(), hits[0].end(), hits[1].begin(),
                             [](const RankedShape& a, const RankedShape& b) {
                               return a.block == b.block && a.best == b.best;
                             });
  }
}

// Stage by stage, the mean of the queries' timings (summed in query order).
QueryTimings mean_stage_timings(const std::vector<QueryTimings>& timings) {
  QueryTimings mean;
  for (const QueryTimings& t : timings) {
    mean.preparation += t.preparation;
    mean.ranking_read += t.ranking_read;
    mean.ranking_search += t.ranking_search;
    mean.stage2 += t.stage2;
  }
  const double n = static_cast<double>(timings.size());
  for (double* stage : {&mean.preparation, &mean.ranking_read, &mean.ranking_search, &mean.stage2})
    *stage /= n;
  return mean;
}

// The retrieval measures over all queries and per class.
void score_retrieval(RetrievalReport& retrieval) {
  retrieval.overall = scores_of(retrieval.queries, nullptr);
  std::set<std::string> labels;
  for (const QueryOutcome& q : retrieval.queries) labels.insert(q.label);
  for (const std::string& label : labels)
    retrieval.by_class[label] = scores_of(retrieval.queries, &label);
}

// Every partial scan as a query: a full ranking of the store, the R survivors matched. With
// `speed` (the default pipeline's run), also the stage timings, the bounded-vs-exhaustive
// comparison and the scans' descriptors for the correspondence stage.
RetrievalReport run_queries(Store& store, const synth::Collection& collection,
                            const BenchOptions& options, const MatchParams& match,
                            SurvivorSelection survivors_by,
                            std::map<std::string, ShapeDescriptor>* query_shapes,
                            SpeedReport* speed, std::vector<std::string>& failures) {
  std::map<std::string, int> stored_of_label;
  for (const ShapeSummary& s : store.list()) ++stored_of_label[s.label];
  const QueryParams params = bench_query_params(store, options, match, survivors_by);
  const std::vector<const ManifestEntry*> partials = partial_scans(collection);

  // Stored blocks once, for the bounded-vs-exhaustive comparison.
  std::vector<ExtremityBlock> blocks;
  if (speed) {
    store.scan_extremities(match.target_extremities,
                           [&](const ExtremityBlock& b) { blocks.push_back(b); });
    speed->ranking = {{.top = 10}, {.top = static_cast<int>(blocks.size())}};
  }
  const std::string stage = speed ? "queries" : "queries, the paper's pipeline";

  RetrievalReport retrieval;
  std::vector<double> vertices;
  std::vector<QueryTimings> stage_timings;
  for (std::size_t q = 0; q < partials.size(); ++q) {
    const ManifestEntry& e = *partials[q];
    const auto start = std::chrono::steady_clock::now();
    QueryResult result;
    try {
      result = run_query(store, collection.path_of(e.file).string(), params);
    } catch (const std::exception& error) {  // a bad scan is reported, the others go on
      if (speed) failures.push_back(std::string("query ") + error.what());
      report(options, stage, static_cast<int>(q + 1), static_cast<int>(partials.size()));
      continue;
    }
    QueryOutcome outcome = query_outcome(e, result, seconds_since(start), stored_of_label[e.label]);
    vertices.push_back(result.scan.mesh.vertex_count());
    if (speed) {
      if (static_cast<int>(q) < ranking_comparison_queries) {
        const int m = match.source_samples;
        compare_rankings(result.scan_shape.samples.geodesics.topLeftCorner(m, m), blocks, match,
                         speed->ranking);
      }
      (*query_shapes)[e.name] = std::move(result.scan_shape);
      speed->query_seconds.push_back(outcome.seconds);
      stage_timings.push_back(result.timings);
    }
    retrieval.queries.push_back(std::move(outcome));
    report(options, stage, static_cast<int>(q + 1), static_cast<int>(partials.size()));
  }
  // No partial scans (e.g. a TOSCA-style folder of complete shapes): retrieval and query
  // speed are not measured; the report says so.
  if (retrieval.queries.empty()) return retrieval;
  if (speed) {
    speed->query_mean_vertices = mean_of(vertices);
    speed->query_stage_means = mean_stage_timings(stage_timings);
  }
  score_retrieval(retrieval);
  return retrieval;
}

// The planned correspondence pairs whose two shapes are available: stored (complete) or
// queried (partial); the others are named in `failures`.
std::vector<CorrespondencePair> available_pairs(
    Store& store, const synth::Collection& collection,
    const std::map<std::string, ShapeDescriptor>& queries, std::vector<std::string>& failures) {
  PairPlanOptions plan;
  plan.hybrids = true;
  // A real collection's classes can hold dozens of poses (SCAPE: 60): three complete pairs
  // per class, as the project owner's protocol matches.
  if (collection.manifest.generator == "isopart synth --from-folder")
    plan.max_complete_pairs_per_class = 3;
  std::set<std::string> available;
  for (const ShapeSummary& s : store.list()) available.insert(s.name);
  for (const auto& [name, shape] : queries) available.insert(name);
  std::vector<CorrespondencePair> pairs;
  for (const CorrespondencePair& p : plan_correspondence_pairs(collection.manifest, plan)) {
    const bool source = available.count(p.source->name) > 0;
    const bool target = available.count(p.target->name) > 0;
    if (source && target)
      pairs.push_back(p);
    else
      failures.push_back(fmt::format("pair {} -> {}: left out, {} failed above", p.source->name,
                                     p.target->name, source ? p.target->name : p.source->name));
  }
  return pairs;
}

// A shape of the correspondence pairs: its descriptor, and for a target its mesh and
// geodesic solver (for eq. 8).
struct InvolvedShape {
  const ManifestEntry* entry = nullptr;
  ShapeDescriptor descriptor;
  int vertex_count = 0;
  Mesh mesh;
  int file_vertices = 0;                   // the length of a per-vertex map from it
  std::unique_ptr<GeodesicSolver> solver;  // targets only
  std::mutex solver_mutex;                 // a solver serves one thread at a time (geodesics.hpp)
};
using InvolvedShapes = std::map<std::string, InvolvedShape>;

// Every shape of the pairs once, its descriptor from the queries (partials) or the store.
void describe_involved(Store& store, const std::map<std::string, ShapeDescriptor>& queries,
                       InvolvedShapes& involved) {
  for (auto& [name, shape] : involved) {
    if (const auto q = queries.find(name); q != queries.end()) {
      shape.descriptor = q->second;
    } else {
      std::optional<StoredShape> stored = store.get(name);
      if (!stored) throw std::runtime_error(store.path() + ": " + name + " is not stored");
      shape.descriptor = std::move(stored->descriptor);
    }
    shape.vertex_count = shape.descriptor.vertex_count;
  }
}

// The meshes of every shape of the pairs (for the per-vertex maps), and the targets'
// geodesic solvers, loaded in parallel.
void load_meshes(InvolvedShapes& involved, const std::set<std::string>& targets,
                 const synth::Collection& collection, GeodesicBackend backend,
                 tbb::task_arena& workers) {
  std::vector<std::pair<InvolvedShape*, bool>> shapes;  // (shape, is a target)
  for (auto& [name, shape] : involved) shapes.emplace_back(&shape, targets.count(name) > 0);
  workers.execute([&] {
    tbb::parallel_for(std::size_t{0}, shapes.size(), [&](std::size_t i) {
      InvolvedShape& t = *shapes[i].first;
      const LoadedMesh loaded = load_mesh(collection.path_of(t.entry->file).string());
      t.file_vertices = vertex_map_length(loaded);
      t.mesh = loaded.mesh;
      if (shapes[i].second) t.solver = make_geodesic_solver(t.mesh, backend);
    });
  });
}

// One match of the pair with `params` (N capped at the target's samples), evaluated
// against the truth.
MatchEvaluation evaluate_pair(const CorrespondencePair& p, const InvolvedShape& source,
                              InvolvedShape& target, MatchParams params, const PairTruth& truth,
                              bool per_vertex) {
  params.target_extremities = std::min(params.target_extremities, target.descriptor.samples.size());
  const MatchResult result = match_shapes(source.descriptor, target.descriptor, params);
  MatchEvaluation e;
  {
    const std::lock_guard solver_lock(target.solver_mutex);
    e = evaluate_match(result, source.descriptor, target.descriptor, target.mesh, *target.solver,
                       truth);
  }
  if (per_vertex)
    evaluate_vertex_map(result, source.mesh, source.file_vertices, source.descriptor, target.mesh,
                        target.descriptor, truth, e);
  e.kappa_true = p.source->scale / p.target->scale;
  return e;
}

// The pair matched with both search measures, and by the paper's pipeline when compared.
PairRecord match_pair(const CorrespondencePair& p, const InvolvedShape& source,
                      InvolvedShape& target, const synth::Collection& collection,
                      const BenchOptions& options) {
  const PairTruth truth = pair_truth(collection, p, source.vertex_count, target.vertex_count);
  PairRecord record;
  record.source = p.source->name;
  record.target = p.target->name;
  record.label = p.source->label;
  record.type = p.type;
  record.scan = p.type == PairType::partial ? p.source->scan : "";
  for (const DistortionMeasure measure :
       {DistortionMeasure::scale_invariant, DistortionMeasure::normalized_geodesic}) {
    MatchParams params = options.match;
    params.measure = measure;
    const bool d1 = measure == DistortionMeasure::scale_invariant;
    (d1 ? record.d1 : record.d2) = evaluate_pair(p, source, target, params, truth, d1);
  }
  if (options.compare_paper) {
    MatchParams params = paper_match_params();
    params.source_samples = options.match.source_samples;
    record.paper = evaluate_pair(p, source, target, params, truth, true);
  }
  return record;
}

// Mean stage times, dense sizes and target sizes over the pairs (the D_iso^(1) search).
void add_pair_speed(const std::vector<PairRecord>& records, const InvolvedShapes& involved,
                    SpeedReport& speed) {
  std::vector<double> combinatorial, dense, dense_size, vertices, vertex_map;
  for (const PairRecord& r : records) {
    vertex_map.push_back(r.d1.seconds_vertex_map + r.paper.seconds_vertex_map);
    combinatorial.push_back(r.d1.seconds_combinatorial);
    dense.push_back(r.d1.seconds_dense);
    dense_size.push_back(r.d1.dense_size);
    vertices.push_back(involved.at(r.target).vertex_count);
  }
  speed.combinatorial_mean = mean_of(combinatorial);
  speed.dense_mean = mean_of(dense);
  speed.dense_size_mean = mean_of(dense_size);
  speed.pair_mean_vertices = mean_of(vertices);
  speed.vertex_map_mean = mean_of(vertex_map);
  speed.vertex_map_total = std::accumulate(vertex_map.begin(), vertex_map.end(), 0.0);
}

// The correspondence pairs, each matched with both search measures; descriptors from
// the store (completes) and from the queries (partials), target meshes for eq. 8.
std::vector<PairRecord> run_correspondences(Store& store, const synth::Collection& collection,
                                            const BenchOptions& options,
                                            const std::map<std::string, ShapeDescriptor>& queries,
                                            const DescriptorParams& indexing, SpeedReport& speed,
                                            std::vector<std::string>& failures) {
  const std::vector<CorrespondencePair> pairs =
      available_pairs(store, collection, queries, failures);
  InvolvedShapes involved;
  std::set<std::string> targets;
  for (const CorrespondencePair& p : pairs) {
    involved[p.source->name].entry = p.source;
    involved[p.target->name].entry = p.target;
    targets.insert(p.target->name);
  }
  describe_involved(store, queries, involved);
  tbb::task_arena workers(std::max(1, options.threads));  // -j: at most this many threads
  load_meshes(involved, targets, collection, indexing.backend, workers);

  std::vector<PairRecord> records(pairs.size());
  std::mutex progress_mutex;
  int done = 0;
  workers.execute([&] {
    tbb::parallel_for(std::size_t{0}, pairs.size(), [&](std::size_t i) {
      const CorrespondencePair& p = pairs[i];
      records[i] = match_pair(p, involved.at(p.source->name), involved.at(p.target->name),
                              collection, options);
      const std::lock_guard lock(progress_mutex);
      report(options, "correspondences", ++done, static_cast<int>(pairs.size()));
    });
  });
  add_pair_speed(records, involved, speed);
  return records;
}

// Stage timings at the paper's mesh sizes: a synthetic human meshed at each size, matched
// against a copy of itself scaled by 0.37.
std::vector<SpeedProbe> run_speed_probes(const std::vector<int>& sizes, const BenchOptions& options,
                                         const DescriptorParams& indexing) {
  std::vector<SpeedProbe> probes;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    if (sizes[i] <= 0) continue;  // none asked for
    report(options, fmt::format("speed probe {} vertices", sizes[i]), 0, 1);
    synth::SymmetricMeshingParams meshing;
    meshing.target_vertices = sizes[i];
    const synth::ClassModel model =
        synth::build_class_model(synth::creature_class("human"), meshing);
    SpeedProbe probe;
    probe.vertices = model.rest.vertex_count();
    auto start = std::chrono::steady_clock::now();
    const ShapeDescriptor target = describe_shape(model.rest, indexing);
    probe.feature_selection = seconds_since(start);
    const ShapeDescriptor source = describe_shape(scaled(model.rest, 0.37), indexing);
    const MatchResult result = match_shapes(source, target, options.match);
    probe.combinatorial = result.seconds_combinatorial;
    probe.dense = result.seconds_dense;
    probe.dense_size = static_cast<int>(result.dense().pairs.size());
    probes.push_back(probe);
    report(options, fmt::format("speed probe {} vertices", sizes[i]), 1, 1);
  }
  return probes;
}

MeasureSummary summarize_measure(const std::vector<const PairRecord*>& records, bool d1) {
  MeasureSummary s;
  std::vector<double> search, dhat, sparse, dense, search_u, dhat_u, sparse_u, dense_u, kappa;
  for (const PairRecord* r : records) {
    const MatchEvaluation& e = d1 ? r->d1 : r->d2;
    ++s.pairs;
    search.push_back(e.search_distortion);
    dhat.push_back(e.dhat_iso);
    kappa.push_back(std::abs(e.kappa / e.kappa_true - 1));
    if (e.has_truth()) {
      ++s.with_truth;
      sparse.push_back(e.d_grd_sparse);
      dense.push_back(e.d_grd_dense);
      s.dense_within_0_1 += e.d_grd_dense <= 0.1;
    }
    if (e.flip_known()) {
      ++s.flips_known;
      s.sparse_flips += e.sparse_flip();
      s.dense_flips += e.dense_flip();
    }
    if (e.flip_known() && !e.dense_flip()) {
      ++s.unflipped;
      search_u.push_back(e.search_distortion);
      dhat_u.push_back(e.dhat_iso);
      sparse_u.push_back(e.d_grd_sparse);
      dense_u.push_back(e.d_grd_dense);
    }
  }
  s.search_distortion = mean_of(search);
  s.dhat_iso = mean_of(dhat);
  s.sparse_d_grd = mean_of(sparse);
  s.dense_d_grd = mean_of(dense);
  s.search_distortion_unflipped = mean_of(search_u);
  s.dhat_iso_unflipped = mean_of(dhat_u);
  s.sparse_d_grd_unflipped = mean_of(sparse_u);
  s.dense_d_grd_unflipped = mean_of(dense_u);
  // Hybrid pairs have no true relative scale (1 is assumed): the report shows the kappa
  // error of partial and complete rows only.
  s.kappa_error_median = median_of(kappa);
  return s;
}

}  // namespace

std::vector<CorrespondenceRow> summarize_pairs(const std::vector<PairRecord>& pairs) {
  std::vector<CorrespondenceRow> rows;
  for (const PairType type : {PairType::partial, PairType::complete, PairType::hybrid}) {
    std::map<std::string, std::vector<const PairRecord*>> by_group;
    std::vector<const PairRecord*> all;
    for (const PairRecord& r : pairs)
      if (r.type == type) {
        by_group[type == PairType::hybrid ? r.source + "-" + r.target : r.label].push_back(&r);
        all.push_back(&r);
      }
    if (all.empty()) continue;
    for (const auto& [group, records] : by_group)
      rows.push_back(
          {group, type, summarize_measure(records, true), summarize_measure(records, false)});
    if (by_group.size() > 1)
      rows.push_back({"all", type, summarize_measure(all, true), summarize_measure(all, false)});
  }
  return rows;
}

ErrorCurve dense_error_curve(const std::vector<PairRecord>& pairs) {
  ErrorCurve curve;
  for (int i = 0; i <= 25; ++i) curve.thresholds.push_back(i / 100.0);
  auto add = [&](const std::string& name, PairType type, bool d1, bool without_flips) {
    std::vector<double> errors;
    for (const PairRecord& r : pairs) {
      const MatchEvaluation& e = d1 ? r.d1 : r.d2;
      if (r.type != type || !e.has_truth()) continue;
      if (without_flips && (!e.flip_known() || e.dense_flip())) continue;
      errors.insert(errors.end(), e.dense_errors.begin(), e.dense_errors.end());
    }
    if (errors.empty()) return;
    std::sort(errors.begin(), errors.end());
    ErrorCurve::Series series{name, static_cast<int>(errors.size()), {}};
    for (const double e : curve.thresholds) {
      const auto within =
          std::upper_bound(errors.begin(), errors.end(), e + 1e-12) - errors.begin();
      series.fraction.push_back(static_cast<double>(within) / static_cast<double>(errors.size()));
    }
    curve.series.push_back(std::move(series));
  };
  for (const PairType type : {PairType::partial, PairType::complete}) {
    const std::string t = to_string(type);
    add(t + ", D1 search", type, true, false);
    add(t + ", D1, no flips", type, true, true);
    add(t + ", D2 search", type, false, false);
  }
  return curve;
}

namespace {

// One row per kind of partial query (plane cuts, range scans) that has any queries:
// row_of(group name, membership predicate) makes a row, count(row) says how many it holds.
template <class RowOf, class Count>
auto kind_rows(const RowOf& row_of, const Count& count) {
  using Row = decltype(row_of(std::string(), [](const QueryOutcome&) { return true; }));
  std::vector<Row> rows;
  const std::pair<std::string, std::string> kinds[] = {{"plane cuts", "plane_cut"},
                                                       {"range scans", "range_scan"}};
  for (const auto& [group, scan] : kinds)
    if (Row row = row_of(group, [&](const QueryOutcome& q) { return q.scan == scan; });
        count(row) > 0)
      rows.push_back(row);
  return rows;
}

}  // namespace

std::vector<InstanceClassRow> instance_class_rows(const std::vector<QueryOutcome>& queries,
                                                  int survivors) {
  const auto row_of = [&](const std::string& group, auto in_group) {
    InstanceClassRow row;
    row.group = group;
    for (const QueryOutcome& q : queries) {
      if (!in_group(q) || q.ranked_names.empty()) continue;
      if (q.source_stored) {
        const auto at = std::find(q.ranked_names.begin(), q.ranked_names.end(), q.source);
        const auto rank = at - q.ranked_names.begin();  // size() when not ranked
        ++row.instance_queries;
        row.instance_first += rank == 0;
        row.instance_top10 += rank < 10 && at != q.ranked_names.end();
        row.instance_survivor += q.stage1_source_rank >= 0 && q.stage1_source_rank < survivors;
      } else {
        ++row.class_queries;
        row.class_first += q.ranked_labels.front() == q.label;
        row.class_survivor += q.stage1_rank >= 0 && q.stage1_rank < survivors;
      }
    }
    return row;
  };
  std::vector<InstanceClassRow> rows = kind_rows(
      row_of, [](const InstanceClassRow& row) { return row.instance_queries + row.class_queries; });
  rows.push_back(row_of("all partials", [](const QueryOutcome&) { return true; }));
  std::set<std::string> labels;
  for (const QueryOutcome& q : queries) labels.insert(q.label);
  for (const std::string& label : labels)
    rows.push_back(row_of(label, [&](const QueryOutcome& q) { return q.label == label; }));
  return rows;
}

std::vector<ConfidenceRow> confidence_rows(const std::vector<QueryOutcome>& queries) {
  const auto row_of = [&](const std::string& group, auto in_group) {
    ConfidenceRow row;
    row.group = group;
    std::vector<ScoredOutcome> outcomes;
    for (const QueryOutcome& q : queries) {
      if (!in_group(q) || q.ranked_labels.empty() || !q.top_confidence) continue;
      outcomes.push_back({*q.top_confidence, q.ranked_labels.front() == q.label});
      row.right += outcomes.back().right;
    }
    row.queries = static_cast<int>(outcomes.size());
    row.auc = roc_auc(outcomes);
    row.bins = reliability_table(outcomes);
    return row;
  };
  std::vector<ConfidenceRow> rows =
      kind_rows(row_of, [](const ConfidenceRow& row) { return row.queries; });
  if (ConfidenceRow all = row_of("all partials", [](const QueryOutcome&) { return true; });
      all.queries > 0)
    rows.push_back(all);
  return rows;
}

std::vector<PipelineRow> compare_pipelines(const BenchResults& results) {
  struct Group {
    std::string name;
    std::function<bool(const std::string& scan)> query;  // which queries
    std::function<bool(const PairRecord&)> pair;         // which pairs
  };
  const std::vector<Group> groups = {
      {"plane cuts", [](const std::string& scan) { return scan != "range_scan"; },
       [](const PairRecord& p) { return p.type == PairType::partial && p.scan != "range_scan"; }},
      {"range scans", [](const std::string& scan) { return scan == "range_scan"; },
       [](const PairRecord& p) { return p.type == PairType::partial && p.scan == "range_scan"; }},
      {"all partials", [](const std::string&) { return true; },
       [](const PairRecord& p) { return p.type == PairType::partial; }},
      {"complete pairs", [](const std::string&) { return false; },
       [](const PairRecord& p) { return p.type == PairType::complete; }},
  };
  const auto retrieval_figures = [&](const std::vector<QueryOutcome>& queries, const Group& g,
                                     PipelineFigures& f) {
    std::vector<RankedRelevance> rankings;
    int recalled = 0;
    for (const QueryOutcome& q : queries) {
      if (!g.query(q.scan)) continue;
      rankings.push_back(q.relevance());
      recalled += q.stage1_rank >= 0 && q.stage1_rank < results.survivors;
    }
    f.queries = static_cast<int>(rankings.size());
    if (rankings.empty()) return;
    const RetrievalScores scores = mean_retrieval_scores(rankings);
    f.nearest_neighbour = scores.nearest_neighbour;
    f.mean_average_precision = scores.mean_average_precision;
    f.stage1_recall = static_cast<double>(recalled) / f.queries;
  };
  const auto pair_figures = [&](const Group& g, bool paper, PipelineFigures& f) {
    std::vector<double> kappa_errors, vertex_errors, vertex_within;
    int curves = 0;
    for (const PairRecord& p : results.correspondence.pairs) {
      if (!g.pair(p)) continue;
      const MatchEvaluation& e = paper ? p.paper : p.d1;
      ++f.pairs;
      if (!e.has_truth()) continue;
      ++f.with_truth;
      f.right_candidate += e.right_candidate_exists;
      f.chosen_right += e.dense_right();
      f.flips_known += e.flip_known();
      f.dense_flips += e.flip_known() && e.dense_flip();
      kappa_errors.push_back(std::abs(e.kappa / e.kappa_true - 1));
      if (!std::isnan(e.vertex_error_x100)) {
        vertex_errors.push_back(e.vertex_error_x100);
        vertex_within.push_back(e.vertex_within_0_1);
      }
      if (!e.vertex_curve.empty()) {
        if (f.vertex_curve.empty()) f.vertex_curve.assign(e.vertex_curve.size(), 0.0);
        for (std::size_t i = 0; i < e.vertex_curve.size(); ++i)
          f.vertex_curve[i] += e.vertex_curve[i];
        ++curves;
      }
    }
    f.kappa_error_median = median_of(kappa_errors);
    f.vertex_error_x100 = mean_of(vertex_errors);
    f.vertex_within_0_1 = mean_of(vertex_within);
    for (double& fraction : f.vertex_curve) fraction /= curves;
  };
  std::vector<PipelineRow> rows;
  for (const Group& g : groups) {
    PipelineRow row;
    row.group = g.name;
    retrieval_figures(results.retrieval.queries, g, row.isopart);
    retrieval_figures(results.paper_retrieval.queries, g, row.paper);
    pair_figures(g, false, row.isopart);
    if (!results.paper_retrieval.queries.empty() ||
        std::any_of(results.correspondence.pairs.begin(), results.correspondence.pairs.end(),
                    [](const PairRecord& p) { return p.paper.has_truth(); }))
      pair_figures(g, true, row.paper);
    if (row.isopart.queries == 0 && row.isopart.pairs == 0) continue;
    rows.push_back(std::move(row));
  }
  return rows;
}

BenchResults run_bench(const BenchOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  BenchResults results;
  std::filesystem::create_directories(options.out);
  const synth::Collection collection = prepare_collection(options, results);
  results.collection = collection.root;
  results.manifest = collection.manifest;
  results.database = options.database.empty() ? options.out / "index.db" : options.database;
  results.match = options.match;
  results.survivors = options.survivors;
  results.threads = options.threads;
  results.survivors_by = options.survivors_by;

  Store store = Store::open(results.database.string());
  index_collection(store, collection, options, results.speed, results.failures);
  results.stored_shapes = store.shape_count();
  results.indexing = indexing_params(store);

  std::map<std::string, ShapeDescriptor> query_shapes;
  results.retrieval = run_queries(store, collection, options, options.match, options.survivors_by,
                                  &query_shapes, &results.speed, results.failures);
  if (options.compare_paper) {
    MatchParams paper = paper_match_params();
    paper.source_samples = options.match.source_samples;
    paper.measure = options.match.measure;
    results.paper_retrieval =
        run_queries(store, collection, options, paper, SurvivorSelection::distortion, nullptr,
                    nullptr, results.failures);
  }
  results.correspondence.pairs = run_correspondences(
      store, collection, options, query_shapes, results.indexing, results.speed, results.failures);
  results.correspondence.rows = summarize_pairs(results.correspondence.pairs);
  results.correspondence.error_curve = dense_error_curve(results.correspondence.pairs);
  results.pipelines = compare_pipelines(results);
  results.instance_class = instance_class_rows(results.retrieval.queries, results.survivors);
  results.confidence = confidence_rows(results.retrieval.queries);
  if (options.compare_paper)
    results.paper_instance_class =
        instance_class_rows(results.paper_retrieval.queries, results.survivors);

  // The preset names the probe sizes also when a collection is given.
  const std::vector<int> probe_sizes = options.speed_probe_vertices.empty()
                                           ? bench_preset(options.preset).speed_probe_vertices
                                           : options.speed_probe_vertices;
  results.speed.probes = run_speed_probes(probe_sizes, options, results.indexing);
  results.total_seconds = seconds_since(start);
  return results;
}

}  // namespace isopart::bench
