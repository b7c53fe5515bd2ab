#include "query_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "area_balance.hpp"
#include "stopwatch.hpp"

namespace isopart {

DescriptorParams indexing_params(Store& store) {
  // Sorted most shapes first: no sizes or run logs need reading for a query.
  const std::vector<ParameterSetCount> sets = store.parameter_sets();
  return sets.empty() ? DescriptorParams{} : sets.front().params;
}

namespace {

// isopart's matcher for a survivor's reported map.
void match_hit(QueryHit& hit, const ShapeDescriptor& scan, const MatchParams& params) {
  const auto start = std::chrono::steady_clock::now();
  MatchParams match = params;
  match.target_extremities =
      std::min(match.target_extremities, hit.shape.descriptor.samples.size());
  hit.match = match_shapes(scan, hit.shape.descriptor, match);
  hit.kappa = hit.match.kappa();
  if (!match.verify) hit.stage2_score = hit.match.dense().dhat_iso;
  hit.refine_seconds += seconds_since(start);
}

// Weight of the local area imbalance in the stage-2 score, chosen among 2 to 8 on real-like
// seeds 1-3 (verification_study --retrieval, 150 partials per three seeds): P@1 69 -> 86
// there, 67 -> 78 on seeds 4-6 and 79 -> 87 on seeds 7-9, all of it on the plane cuts (38
// -> 55, 40 -> 51, 45 -> 53 of 90); range scans keep their ranking.
constexpr double area_imbalance_weight = 6;

// Weight of the chord imbalance (chord_balance.hpp), chosen among 10 to 45 with the pair
// length (4 to all pairs) and clamp (0.15 to 0.6) on real-like seeds 1-3 on top of the area
// term: P@1 86 -> 94 there, 78 -> 83 on seeds 4-6 and 87 -> 92 on seeds 7-9, no seed lower;
// range scans 92 -> 101 of 180, plane cuts 159 -> 168 of 270. Any weight 15-35 at pair
// lengths 6-9 r scored 266-270 of 450 against 251.
constexpr double chord_imbalance_weight = 25;

// The first hits by stage-2 score are re-ranked once isopart's matcher has refined their
// maps, which see the scan better than the paper's five-anchor map does: the score is
// (stage-2 score)^(1 - a) (eq. 7 of the refined map)^a exp(w_c x its chord imbalance + w_a x
// its area imbalance). The default --top 10 matches them anyway; a shorter list still
// matches the first 5, so that its hits are those of a longer one. The chord term alone
// (the first 3, a = 0, w_a = 0, w_c = 10) gave P@1 269 -> 276 of 450 on real-like seeds 1-9
// (verification_study --retrieval). The first 3, 5 or 10 and a 0.2-0.5, w_c 5-25, w_a 3-9
// were chosen on seeds 1-9 (from 278 of 450: 286 at best for 3, 292 for 5, 294 for 10) and
// checked on six seeds never used for choosing (10-15: 178 of 300 -> 192, 198, 198).
constexpr int verified_rerank = 5;
constexpr double verified_distortion_exponent = 0.5;  // a
constexpr double verified_chord_weight = 15;          // w_c
constexpr double verified_area_weight = 6;            // w_a

// The stage-2 score of a survivor under isopart's rule (QueryHit::stage2_score): eq. 7 of
// the paper's dense map times exp(w_a * its local area imbalance + w_c * its chord
// imbalance), which needs no refined map. The area term tells apart shapes whose limbs
// have the scan's lengths but not its thickness where a scan has samples far from its
// boundary; the chord term sees thickness (and bending) on any scan, a range scan too.
void score_hit(QueryHit& hit, const ShapeDescriptor& scan, const MatchParams& params) {
  const auto start = std::chrono::steady_clock::now();
  MatchParams paper = paper_match_params();
  paper.source_samples = params.source_samples;
  paper.measure = params.measure;
  paper.target_extremities = std::min(
      {paper.target_extremities, params.target_extremities, hit.shape.descriptor.samples.size()});
  const MatchResult map = match_shapes(scan, hit.shape.descriptor, paper);
  const std::optional<double> imbalance =
      area_imbalance(scan, hit.shape.descriptor, map.dense().pairs, map.kappa());
  // The matcher measured the chord imbalance of every dense map it made (0 when none).
  hit.stage2_score =
      map.dense().dhat_iso * std::exp(area_imbalance_weight * imbalance.value_or(0) +
                                      chord_imbalance_weight * map.best().chord_imbalance);
  hit.refine_seconds += seconds_since(start);
}

}  // namespace

int require_stored_shapes(Store& store) {
  const int count = store.shape_count();
  if (count == 0)
    throw std::runtime_error(store.path() + ": no shapes stored (run `isopart index` first)");
  return count;
}

QueryResult run_query(Store& store, const std::string& scan_path, const QueryParams& params) {
  require_stored_shapes(store);  // before the scan is read: the store's fault comes first
  return run_query(
      store, prepare_scan(scan_path, indexing_params(store), params.match.source_samples), params);
}

QueryResult run_query(Store& store, PreparedScan scan, const QueryParams& params) {
  QueryResult result;
  result.stored_shapes = require_stored_shapes(store);
  result.scan = std::move(scan.scan);
  result.scan_shape = std::move(scan.shape);
  result.timings.preparation = scan.seconds;

  auto start = std::chrono::steady_clock::now();
  std::vector<ExtremityBlock> blocks;
  store.scan_extremities(params.match.target_extremities, [&](const ExtremityBlock& block) {
    if (!params.label || block.label == *params.label) blocks.push_back(block);
  });
  result.timings.ranking_read = seconds_since(start);

  start = std::chrono::steady_clock::now();
  const int m = params.match.source_samples;
  const Eigen::MatrixXd query_geodesics = result.scan_shape.samples.geodesics.topLeftCorner(m, m);
  const auto ranked =
      rank_shapes(query_geodesics, blocks, ranking_params(params), &result.ranking_stats);
  result.timings.ranking_search = seconds_since(start);

  start = std::chrono::steady_clock::now();
  for (const RankedShape& r : ranked)
    result.hits.push_back(stage_one_hit(r, blocks[r.block], query_geodesics));
  mark_survivors(result.hits, params);
  // Stored records are read here, one connection, one thread; matched below.
  for (QueryHit& hit : result.hits)
    if (hit.refined) attach_record(hit, survivor_record(store, hit.name));
  result.survivors_verified = refine_hits(result.hits, result.scan_shape, params);
  result.timings.refinement = seconds_since(start);
  return result;
}

QueryHit stage_one_hit(const RankedShape& ranked, const ExtremityBlock& block,
                       const Eigen::MatrixXd& query_geodesics) {
  QueryHit hit;
  hit.name = block.name;
  hit.label = block.label;
  hit.search_distortion = ranked.best.distortion;
  hit.best = ranked.best;
  const int n = static_cast<int>(block.geodesics.rows());
  hit.kappa =
      scale_factor(query_geodesics, block.geodesics.topLeftCorner(n, n), sample_pairs(ranked.best));
  return hit;
}

void mark_survivors(std::vector<QueryHit>& hits, const QueryParams& params) {
  const auto survivors = static_cast<std::size_t>(stage_one_survivors(params));
  if (hits.size() > survivors) hits.resize(survivors);
  for (std::size_t r = 0; r < hits.size() && static_cast<int>(r) < params.refine; ++r)
    hits[r].refined = true;
}

StoredShape survivor_record(Store& store, const std::string& name) {
  std::optional<StoredShape> shape = store.get(name);
  if (!shape) throw std::runtime_error(name + ": removed during the query");
  return std::move(*shape);
}

void attach_record(QueryHit& hit, StoredShape record) {
  hit.shape = std::move(record);
  hit.source_path = hit.shape.source_path;
}

int stage_one_survivors(const QueryParams& params) {
  return std::max(params.top, params.refine);
}

RankingParams ranking_params(const QueryParams& params) {
  RankingParams ranking;
  ranking.extremities = params.match.target_extremities;
  ranking.measure = params.match.measure;
  ranking.top = stage_one_survivors(params);
  ranking.max_score = params.max_score;
  ranking.threads = params.threads;
  ranking.exhaustive = params.exhaustive;
  return ranking;
}

int refine_hits(std::vector<QueryHit>& hits, const ShapeDescriptor& scan_shape,
                const QueryParams& params) {
  // Stage 2 on `threads` workers (each hit is independent): the survivors scored and
  // re-ranked by their stage-2 score (stable, so ties keep the ranking order), the list cut
  // to --top, and the reported survivors matched (at least verified_rerank, re-scored with
  // their refined maps). Under isopart's rule the score needs no
  // refined map, so survivors cut from the list are never matched; under the paper's rule
  // (and --no-verify) the score is the match's own, so every survivor is matched first.
  tbb::task_arena workers(std::max(1, params.threads));
  const auto for_each_refined = [&](auto&& work) {
    const auto end =
        std::partition_point(hits.begin(), hits.end(), [](const QueryHit& h) { return h.refined; });
    const auto count = static_cast<std::size_t>(end - hits.begin());
    workers.execute(
        [&] { tbb::parallel_for(std::size_t{0}, count, [&](std::size_t r) { work(hits[r]); }); });
    return end;
  };
  const bool score_first = params.match.verify;
  const auto refined_end = for_each_refined([&](QueryHit& hit) {
    if (score_first)
      score_hit(hit, scan_shape, params.match);
    else
      match_hit(hit, scan_shape, params.match);
  });
  const auto scored = static_cast<int>(refined_end - hits.begin());
  const auto by_stage2_score = [](const QueryHit& a, const QueryHit& b) {
    return a.stage2_score < b.stage2_score;
  };
  const auto keep_first = [&](int count) {
    if (static_cast<int>(hits.size()) > count) hits.resize(count);
  };
  std::stable_sort(hits.begin(), refined_end, by_stage2_score);
  if (!score_first) {
    keep_first(params.top);
    return scored;
  }
  // The reported survivors (and at least the first verified_rerank) matched by isopart's
  // matcher; the first verified_rerank re-ranked with their refined maps' scores.
  keep_first(std::max(params.top, verified_rerank));
  const auto matched_end =
      for_each_refined([&](QueryHit& hit) { match_hit(hit, scan_shape, params.match); });
  const auto rerank_end =
      hits.begin() + std::min<std::ptrdiff_t>(verified_rerank, matched_end - hits.begin());
  for (auto hit = hits.begin(); hit != rerank_end; ++hit) {
    const MatchResult& map = hit->match;
    const double area =
        area_imbalance(scan_shape, hit->shape.descriptor, map.dense().pairs, map.kappa())
            .value_or(0);
    hit->stage2_score =
        std::pow(hit->stage2_score, 1 - verified_distortion_exponent) *
        std::pow(map.dense().dhat_iso, verified_distortion_exponent) *
        std::exp(verified_chord_weight * map.best().chord_imbalance + verified_area_weight * area);
  }
  std::stable_sort(hits.begin(), rerank_end, by_stage2_score);
  keep_first(params.top);
  return scored;
}

}  // namespace isopart
