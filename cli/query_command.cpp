// `isopart query DB SCAN`: rank the stored shapes against a partial scan, match the survivors.
#include <fmt/core.h>
#include <cmath>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "commands.hpp"
#include "correspondence_export.hpp"
#include "hit_order.hpp"
#include "input_report.hpp"
#include "match_options.hpp"
#include "query_run.hpp"
#include "rank_world.hpp"
#include "report_format.hpp"
#include "result_pages.hpp"
#include "sharded_query.hpp"
#include "vertex_map.hpp"

namespace {

struct QueryOptions {
  std::string database, scan, label, export_dir, html;
  std::string shards;  // a sharded collection's folder instead of DB
  isopart_cli::MatchOptions match;
  int top = isopart::QueryParams{}.top, survivors = isopart::QueryParams{}.survivors;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  double max_distortion = std::numeric_limits<double>::infinity();
  double min_confidence = 0;  // 0: off
  bool exhaustive = false, json = false;
  std::string survivors_by = "both";  // "both" | "signature" | "distortion" (with --paper)
  isopart::Stage2Scoring scoring;
};

// The scan's map for every vertex into a matched hit's stored mesh, in file vertex ids, of
// the scan file's length (-1: none).
std::vector<int> hit_vertex_map(const isopart::QueryHit& hit, const isopart::QueryResult& result,
                                const isopart::Mesh& stored) {
  using namespace isopart;
  const std::vector<int> image =
      vertex_map(result.scan.mesh, result.scan_shape, stored, hit.shape.descriptor,
                 hit.match.dense().pairs, hit.match.kappa());
  return file_vertex_map(image, result.scan.mesh, vertex_map_length(result.scan), stored);
}

nlohmann::json hit_json(const isopart::QueryHit& hit, const isopart::QueryResult& result,
                        int rank) {
  using namespace isopart;
  nlohmann::json j = {{"rank", rank},       {"name", hit.name},
                      {"label", hit.label}, {"search_distortion", hit.search_distortion},
                      {"kappa", hit.kappa}, {"matched", hit.matched}};
  if (!std::isnan(hit.signature_distance)) j["signature_distance"] = hit.signature_distance;
  j["order_score"] = order_score(hit.ordering);
  j["confidence"] = hit.confidence ? nlohmann::json(*hit.confidence) : nlohmann::json(nullptr);
  if (hit.confidence_evidence) {
    const ConfidenceEvidence& e = *hit.confidence_evidence;
    j["confidence_terms"] = {{"label_margin", e.label_margin},
                             {"label_agreement", e.label_agreement},
                             {"label_share", e.label_share},
                             {"dhat_iso", e.dhat_iso},
                             {"rank", e.rank}};
  }
  nlohmann::json order = {{"tier", to_string(hit.ordering.tier)}};
  for (const auto& [part, value] : order_parts(hit.ordering)) order[part] = value;
  j["order"] = std::move(order);
  if (hit.matched) {
    const MatchResult& match = hit.match;
    const ShapeDescriptor& stored = hit.shape.descriptor;
    j["dhat_iso"] = match.dense().dhat_iso;
    j["stage2_score"] = hit.stage2_score;
    j["verification_score"] = match.score();
    j["pair_consistency"] = match.best().verification.pair_consistency;
    j["orientation"] = match.best().orientation;
    j["mirror_composed"] = match.best().mirror_composed;
    j["sparse"] = to_file_vertices(sample_pairs(match.sparse()), result.scan_shape, stored);
    j["dense"] = to_file_vertices(match.dense().pairs, result.scan_shape, stored);
    j["chosen_candidate"] = match.chosen;
    j["seconds"] = hit.match_seconds;
    try {  // the stored file may have moved since indexing
      j["vertex_map"] = hit_vertex_map(hit, result, load_mesh(hit.source_path).mesh);
    } catch (const std::exception& e) {
      fmt::print(stderr, "isopart query: hit {} '{}' has no vertex map: {}\n", rank,
                 isopart_cli::printable(hit.name), isopart_cli::printable(e.what()));
    }
  }
  return j;
}

// Returns the number of matched hits that could not be exported.
int export_hits(const QueryOptions& options, const isopart::QueryResult& result) {
  using namespace isopart;
  int failures = 0;
  for (std::size_t r = 0; r < result.hits.size(); ++r) {
    const QueryHit& hit = result.hits[r];
    if (!hit.matched) continue;
    try {
      const Mesh stored = load_mesh(hit.source_path).mesh;
      export_correspondence(options.export_dir, fmt::format("{}_{}", r + 1, hit.name),
                            result.scan.mesh, result.scan_shape, stored, hit.shape.descriptor,
                            hit.match.dense().pairs, hit.kappa);
      export_vertex_map(options.export_dir, fmt::format("{}_{}", r + 1, hit.name),
                        hit_vertex_map(hit, result, stored));
    } catch (const std::exception& e) {  // the stored file may have moved since indexing
      fmt::print(stderr, "isopart query: hit {} '{}' not exported: {}\n", r + 1,
                 isopart_cli::printable(hit.name), isopart_cli::printable(e.what()));
      ++failures;
    }
  }
  return failures;
}

void print_result(const QueryOptions& options, const isopart::QueryResult& result,
                  const nlohmann::json& sharded = nullptr);

isopart::InputChanges scan_changes(const isopart::QueryResult& result) {
  return isopart::input_changes(result.scan, result.scan_shape.measured_vertex_count);
}

isopart::QueryParams query_params(const QueryOptions& options) {
  using namespace isopart;
  QueryParams params;
  params.match = isopart_cli::match_params(options.match);
  params.top = options.top;
  params.survivors = options.survivors;
  if (!options.label.empty()) params.label = options.label;
  params.max_distortion = options.max_distortion;
  params.threads = options.threads;
  params.exhaustive = options.exhaustive;
  params.survivors_by = options.survivors_by == "distortion" || options.match.paper
                            ? SurvivorSelection::distortion
                        : options.survivors_by == "signature" ? SurvivorSelection::pair_signature
                                                              : SurvivorSelection::both;
  params.scoring = options.scoring;
  return params;
}

void run(const QueryOptions& options) {
  using namespace isopart;
  Store store = Store::open(options.database, {.create_if_missing = false, .read_only = true});
  const QueryParams params = query_params(options);
  const QueryResult result = run_query(store, options.scan, params);
  int export_failures = options.export_dir.empty() ? 0 : export_hits(options, result);
  bool view_written = false;
  if (!options.html.empty()) {
    try {
      export_failures += isopart_cli::write_query_page(result, options.scan, options.html);
      view_written = true;
    } catch (const std::exception& e) {
      fmt::print(stderr, "isopart query: view not written: {}\n", isopart_cli::printable(e.what()));
      ++export_failures;
    }
  }
  print_result(options, result);
  if (view_written)
    fmt::print(options.json ? stderr : stdout, "\nview: {} (open it in a browser)\n",
               isopart_cli::printable(options.html));
  // The report is printed all the same; the exit status says that exports are missing.
  if (export_failures > 0) throw ExitStatus{1};
}

nlohmann::json sharded_json(const isopart::ShardedQueryStats& s) {
  return {{"ranks", s.ranks},
          {"shards", s.shards},
          {"shards_on_rank_0", s.shards_scanned_here},
          {"bound_exchanges", s.bound_exchanges},
          {"seconds",
           {{"scan_rank_0", s.scan_seconds},
            {"exchange_wait", s.exchange_wait_seconds},
            {"hits_gather", s.gather_seconds},
            {"records_gather", s.records_seconds}}},
          {"message_bytes",
           {{"scan", s.scan_message_bytes},
            {"hits", s.hits_message_bytes},
            {"records", s.records_message_bytes}}}};
}

// `isopart query --shards DIR SCAN`: every rank takes part; rank 0 reports.
void run_sharded(const QueryOptions& options) {
  using namespace isopart;
  const std::unique_ptr<RankGroup> group = isopart_cli::join_rank_world();
  isopart_cli::run_on_ranks(*group, [&] {
    const ShardedQueryResult sharded =
        run_sharded_query(options.shards, options.scan, query_params(options), *group);
    if (group->rank() != 0) return;
    const int export_failures =
        options.export_dir.empty() ? 0 : export_hits(options, sharded.result);
    print_result(options, sharded.result, sharded_json(sharded.stats));
    if (export_failures > 0) throw ExitStatus{1};
  });
}

// "no stored shape matches (best confidence 0.12 < 0.5)".
std::string no_match_text(std::optional<double> best, double min_confidence) {
  if (!best)
    return fmt::format(
        "no stored shape matches (no hit has a confidence, which needs stage 2 under isopart's "
        "rule; --min-confidence {:.2f})",
        min_confidence);
  return fmt::format("no stored shape matches (best confidence {:.2f} < {:.2f})", *best,
                     min_confidence);
}

// The best confidence among the hits (hit_confidence.hpp).
std::optional<double> best_hit_confidence(const isopart::QueryResult& result) {
  std::vector<std::optional<double>> confidences;
  for (const isopart::QueryHit& hit : result.hits) confidences.push_back(hit.confidence);
  return isopart::best_confidence(confidences);
}

void print_result(const QueryOptions& options, const isopart::QueryResult& result,
                  const nlohmann::json& sharded) {
  using namespace isopart;
  const std::optional<double> best = best_hit_confidence(result);
  const bool match = is_match(!result.hits.empty(), best, options.min_confidence);
  const QueryTimings& t = result.timings;
  nlohmann::json timings = {{"preparation", t.preparation},
                            {"ranking_read", t.ranking_read},
                            {"ranking_search", t.ranking_search},
                            {"stage2", t.stage2}};
  if (options.json) {
    nlohmann::json out;
    out["query"] = options.scan;
    out["database"] = options.database;
    out["stored_shapes"] = result.stored_shapes;
    out["survivors_matched"] = result.survivors_matched;
    out["query_vertices"] = result.scan.mesh.vertex_count();
    out["input"] = isopart_cli::input_json(scan_changes(result));
    out["measure"] = options.match.measure;
    out["exhaustive"] = options.exhaustive;
    out["match"] = match;
    out["min_confidence"] = options.min_confidence;
    out["best_confidence"] = best ? nlohmann::json(*best) : nlohmann::json(nullptr);
    out["hits"] = nlohmann::json::array();
    for (std::size_t r = 0; r < result.hits.size(); ++r)
      out["hits"].push_back(hit_json(result.hits[r], result, static_cast<int>(r) + 1));
    out["ranking"] = {{"shapes_scanned", result.ranking_stats.shapes_scanned},
                      {"shapes_abandoned", result.ranking_stats.shapes_abandoned},
                      {"maps_scored", result.ranking_stats.complete_maps_scored}};
    out["timings"] = timings;
    if (!sharded.is_null()) out["sharded"] = sharded;
    isopart_cli::print_json(out);
    return;
  }
  fmt::print("query {}: {} vertices, {} samples; {} stored shapes\n",
             isopart_cli::printable(options.scan), result.scan.mesh.vertex_count(),
             result.scan_shape.samples.size(), result.stored_shapes);
  fmt::print("input: {}\n\n", input_changes_text(scan_changes(result)));
  if (result.hits.empty()) {
    fmt::print("no stored shape scores within the limits given\n");
    return;
  }
  if (!match)
    fmt::print("{}; the nearest stored shapes:\n\n", no_match_text(best, options.min_confidence));
  isopart_cli::Table table({"rank", "name", "label", "order score", "placed by", "confidence",
                            "D_iso", "stage 2", "verification", "kappa", "time (s)"});
  for (std::size_t r = 0; r < result.hits.size(); ++r) {
    const QueryHit& hit = result.hits[r];
    const HitOrdering& order = hit.ordering;
    table.add({fmt::format("{}", r + 1), hit.name, hit.label,
               fmt::format("{:.6f}", order_score(order)),
               fmt::format("{} {:.4f}", to_string(order.tier), order.tier_score),
               hit.confidence ? fmt::format("{:.3f}", *hit.confidence) : "-",
               fmt::format("{:.4f}", hit.search_distortion),
               order.tier != OrderTier::stage1 ? fmt::format("{:.4f}", order.stage2_score) : "-",
               hit.matched ? fmt::format("{:.3f}", hit.match.score()) : "-",
               fmt::format("{:.4f}", hit.kappa),
               hit.matched ? fmt::format("{:.3f}", hit.match_seconds) : "-"});
  }
  table.print();
  fmt::print(
      "\n{}.\n{}\n"
      "D_iso = stage 1 (ranking scan); stage 2 = s2, D^_iso (eq. 7) of the paper's dense map "
      "weighted by its area and chord imbalances; verification = the reported map's "
      "verification score, inliers / (scan dense samples + unexplained stored samples); "
      "kappa = the query's scale relative to the hit. "
      "Timings (s): preparation {:.3f}, ranking {:.3f} (read {:.3f}), stage 2 {:.3f}; "
      "{} of {} shapes abandoned early\n",
      order_score_legend(), confidence_legend(), t.preparation, t.ranking_read + t.ranking_search,
      t.ranking_read, t.stage2, result.ranking_stats.shapes_abandoned,
      result.ranking_stats.shapes_scanned);
}

// The weights of the stage-2 score and the re-rank (query/stage2_scoring.hpp).
void add_scoring_options(CLI::App& cmd, isopart::Stage2Scoring& scoring) {
  const auto weight = [&](const char* name, double& value, const char* what) {
    cmd.add_option(name, value, what)->check(CLI::NonNegativeNumber)->capture_default_str();
  };
  weight("--stage2-area-weight", scoring.stage2_area_weight,
         "stage 2: weight of the local area imbalance (w_area)");
  weight("--stage2-chord-weight", scoring.stage2_chord_weight,
         "stage 2: weight of the chord imbalance (w_chord)");
  cmd.add_option("--rerank-count", scoring.rerank_count,
                 "survivors re-ranked with their refined maps")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--rerank-exponent", scoring.rerank_refined_exponent,
                 "re-rank: the refined map's share of the score (alpha)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  weight("--rerank-chord-weight", scoring.rerank_chord_weight,
         "re-rank: weight of the refined map's chord imbalance (w'_chord)");
  weight("--rerank-area-weight", scoring.rerank_area_weight,
         "re-rank: weight of the refined map's local area imbalance (w'_area)");
  cmd.add_flag_function(
      "--no-rigid-fit", [&scoring](std::int64_t) { scoring.rigid_fit_tier = false; },
      "no rigid fit of the survivors' maps: the hits a scan fits as stored are not placed first "
      "(intrinsic scores alone)");
}

}  // namespace

void add_query_command(CLI::App& app) {
  auto options = std::make_shared<QueryOptions>();
  CLI::App* cmd = app.add_subcommand("query", "Rank stored shapes against a (partial) scan");
  // Both positionals are checked in the callback: with --shards there is no DB.
  cmd->add_option("DB", options->database, "database written by isopart index");
  cmd->add_option("SCAN", options->scan, "query mesh");
  cmd->add_option("--shards", options->shards,
                  "query this sharded collection's folder instead of DB (under mpirun the "
                  "ranks scan its shards together)");
  cmd->add_option("--top", options->top, "hits reported (at least 1)")->capture_default_str();
  cmd->add_option("--survivors", options->survivors,
                  "stage-1 survivors stage 2 matches with dense maps (R)")
      ->capture_default_str();
  isopart_cli::add_hidden_alias(*cmd, "--refine", options->survivors);
  cmd->add_option("--label", options->label, "only stored shapes with this label");
  cmd->add_option("--max-distortion", options->max_distortion,
                  "only hits with stage 1's D_iso at most this");
  isopart_cli::add_hidden_alias(*cmd, "--max-score", options->max_distortion);
  cmd->add_option("--min-confidence", options->min_confidence,
                  "say \"no stored shape matches\" (exit code 0, JSON \"match\": false) when no "
                  "hit's confidence reaches this (0: off; recommended: 0.4, measured in "
                  "docs/experiments/2026-12-25-hit-confidence.md)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  isopart_cli::add_match_options(*cmd, options->match);
  isopart_cli::add_threads_option(*cmd, "-j,--threads", options->threads,
                                  "threads for the ranking scan and stage 2 (default: all cores)");
  cmd->add_flag("--exhaustive", options->exhaustive, "brute-force every map (for checking)");
  cmd->add_option("--survivors-by", options->survivors_by,
                  "what picks the R survivors: both (the two rankings in turn), signature (the "
                  "pair signature nearest the scan's) or distortion (the paper's least D_iso; "
                  "the default with --paper)")
      ->check(CLI::IsMember({"both", "signature", "distortion"}))
      ->capture_default_str();
  add_scoring_options(*cmd, options->scoring);
  cmd->add_option("--export", options->export_dir,
                  "write colored PLY pairs and per-vertex maps (text) of matched hits here");
  cmd->add_option("--html", options->html,
                  "write a self-contained HTML page: the scan beside each matched hit in 3D");
  cmd->add_flag("--json", options->json, "print one JSON object");
  cmd->callback([options] {
    isopart_cli::require_at_least("--top", options->top, 1);
    isopart_cli::require_at_least("--survivors", options->survivors, 0);
    if (!options->shards.empty()) {
      if (options->scan.empty()) options->scan = options->database;
      options->database = options->shards;
      if (options->scan.empty()) throw CLI::RequiredError("SCAN");
      run_sharded(*options);
      return;
    }
    if (options->database.empty()) throw CLI::RequiredError("DB");
    if (options->scan.empty()) throw CLI::RequiredError("SCAN");
    run(*options);
  });
}
