#include "query_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "area_balance.hpp"
#include "pair_signature.hpp"
#include "parameter_sets.hpp"
#include "rigid_fit.hpp"
#include "stopwatch.hpp"
#include "worker_threads.hpp"

namespace isopart {

DescriptorParams indexing_params(Store& store) {
  // No sizes or run logs need reading for a query.
  const std::vector<ParameterSetCount> sets = store.parameter_sets();
  const std::string mixed = mixed_parameter_sets_problem(store.path(), sets);
  if (!mixed.empty()) throw std::runtime_error(mixed);
  return sets.empty() ? DescriptorParams{} : sets.front().params;
}

namespace {

// The candidates of a match whose dense maps a rigid fit starts from: the chosen one and the
// `other_starts` others whose pairs alone fit a similarity best, so that a right map the
// matcher did not choose (it chose a half turn, say) is tried too. Two for a matched hit's
// match; none for stage 2's (the paper's five candidates): there they moved no hit on the
// development queries (docs/experiments/2026-12-25-rigid-fit.md).
constexpr int matched_rigid_fit_other_starts = 2;
std::vector<int> rigid_fit_starts(const ShapeDescriptor& scan, const ShapeDescriptor& target,
                                  const MatchResult& match, int other_starts) {
  std::vector<std::pair<double, int>> others;
  for (int c = 0; other_starts > 0 && c < static_cast<int>(match.candidates.size()); ++c)
    if (c != match.chosen)
      if (const std::optional<double> r =
              pair_fit_residual(scan, target, match.candidates[c].dense.pairs))
        others.emplace_back(*r, c);
  const auto kept = std::min<std::size_t>(static_cast<std::size_t>(other_starts), others.size());
  std::partial_sort(others.begin(), others.begin() + static_cast<std::ptrdiff_t>(kept),
                    others.end());
  std::vector<int> starts = {match.chosen};
  for (std::size_t k = 0; k < kept; ++k) starts.push_back(others[k].second);
  return starts;
}

// The least residual of the rigid fits from a match's starts; NaN when none could be made.
double least_rigid_residual(const ShapeDescriptor& scan, const ShapeDescriptor& target,
                            const MatchResult& match, int other_starts) {
  double least = std::numeric_limits<double>::quiet_NaN();
  for (const int c : rigid_fit_starts(scan, target, match, other_starts))
    if (const std::optional<RigidFit> fit =
            rigid_fit(scan, target, match.candidates[c].dense.pairs))
      least = std::fmin(least, fit->residual);
  return least;
}

// isopart's matcher for a survivor's reported map.
void match_hit(QueryHit& hit, const ShapeDescriptor& scan, const MatchParams& params,
               bool rigid_fit_tier) {
  const auto start = std::chrono::steady_clock::now();
  MatchParams match = params;
  match.target_extremities =
      std::min(match.target_extremities, hit.shape.descriptor.samples.size());
  hit.match = match_shapes(scan, hit.shape.descriptor, match);
  hit.kappa = hit.match.kappa();
  if (match.verify && rigid_fit_tier)
    hit.ordering.rigid_residual = std::fmin(
        hit.ordering.rigid_residual, least_rigid_residual(scan, hit.shape.descriptor, hit.match,
                                                          matched_rigid_fit_other_starts));
  if (!match.verify) {
    hit.stage2_score = hit.match.dense().dhat_iso;
    hit.ordering.tier = OrderTier::stage2;
    hit.ordering.tier_score = hit.ordering.stage2_score = hit.stage2_score;
    hit.ordering.stage2 = {hit.stage2_score, 0, 0};
    hit.ordering.stage2_weighted = false;
  }
  hit.match_seconds += seconds_since(start);
}

// The stage-2 score of a survivor under isopart's rule (QueryHit::stage2_score,
// stage2_scoring.hpp), which needs no refined map.
void score_hit(QueryHit& hit, const ShapeDescriptor& scan, const MatchParams& params,
               const Stage2Scoring& scoring) {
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
  hit.stage2_score = stage2_score(scoring, map.dense().dhat_iso, imbalance.value_or(0),
                                  map.best().chord_imbalance);
  hit.ordering.tier = OrderTier::stage2;
  hit.ordering.tier_score = hit.ordering.stage2_score = hit.stage2_score;
  hit.ordering.stage2 = {map.dense().dhat_iso, imbalance.value_or(0), map.best().chord_imbalance};
  if (scoring.rigid_fit_tier)
    hit.ordering.rigid_residual = least_rigid_residual(scan, hit.shape.descriptor, map, 0);
  hit.match_seconds += seconds_since(start);
}

// The confidence of every matched hit (in list order) from its own terms and the
// scored survivors' s2; the labels of the first `reranked` hits give the label agreement.
void fill_confidences(std::vector<QueryHit>& hits, const std::vector<SurvivorScore>& survivors,
                      int reranked, const LabelCounts& stored_labels) {
  std::vector<std::string> reranked_labels;
  for (std::size_t r = 0; r < hits.size() && static_cast<int>(r) < reranked; ++r)
    reranked_labels.push_back(hits[r].label);
  for (std::size_t r = 0; r < hits.size(); ++r) {
    QueryHit& hit = hits[r];
    if (!hit.matched) continue;
    const ConfidenceEvidence evidence =
        confidence_evidence(hit.label, hit.ordering.stage2_score, hit.match.dense().dhat_iso,
                            static_cast<int>(r), survivors, reranked_labels, stored_labels);
    hit.confidence =
        hit.ordering.tier == OrderTier::rigid_fit ? rigid_fit_confidence : hit_confidence(evidence);
    hit.confidence_evidence = evidence;
  }
}

// "DB: no stored shape has the label 'L' (labels: a, b, c)".
std::string no_such_label(Store& store, const std::string& label,
                          const std::set<std::string>& labels) {
  std::string known;
  for (const std::string& l : labels)
    if (!l.empty()) known += (known.empty() ? "" : ", ") + l;
  return store.path() + ": no stored shape has the label '" + label + "' (" +
         (known.empty() ? "no stored shape is labelled" : "labels: " + known) + ")";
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
  std::set<std::string> labels;
  LabelCounts stored_labels;
  store.scan_extremities(params.match.target_extremities, [&](const ExtremityBlock& block) {
    ++stored_labels[block.label];
    if (!params.label || block.label == *params.label) blocks.push_back(block);
    if (params.label && blocks.empty()) labels.insert(block.label);
  });
  if (params.label && blocks.empty())
    throw std::runtime_error(no_such_label(store, *params.label, labels));
  result.timings.ranking_read = seconds_since(start);

  start = std::chrono::steady_clock::now();
  const int m = params.match.source_samples;
  const Eigen::MatrixXd query_geodesics = result.scan_shape.samples.geodesics.topLeftCorner(m, m);
  result.hits = stage_one_order(
      stage_one_candidates(query_geodesics, scan_pair_signature(result.scan_shape, params), blocks,
                           params, &result.ranking_stats),
      params);
  result.timings.ranking_search = seconds_since(start);

  start = std::chrono::steady_clock::now();
  mark_survivors(result.hits, params);
  // Stored records are read here, one connection, one thread; matched below.
  for (QueryHit& hit : result.hits)
    if (hit.matched) attach_record(hit, survivor_record(store, hit.name));
  result.survivors_matched = match_survivors(result.hits, result.scan_shape, params, stored_labels);
  result.timings.stage2 = seconds_since(start);
  return result;
}

std::vector<float> scan_pair_signature(const ShapeDescriptor& scan, const QueryParams& params) {
  if (params.survivors_by == SurvivorSelection::distortion) return {};
  return pair_signature(scan);
}

std::vector<QueryHit> stage_one_candidates(const Eigen::MatrixXd& query_geodesics,
                                           std::span<const float> scan_signature,
                                           const std::vector<ExtremityBlock>& blocks,
                                           const QueryParams& params, RankingStats* stats) {
  std::vector<QueryHit> hits;
  const RankingParams ranking = ranking_params(params);
  std::map<std::string, std::size_t, std::less<>> hit_of_name;
  if (params.survivors_by != SurvivorSelection::distortion)
    for (const SignatureRanked& r :
         rank_by_signature(query_geodesics, scan_signature, blocks, ranking, stats)) {
      hit_of_name.emplace(blocks[r.block].name, hits.size());
      hits.push_back(stage_one_hit({r.block, r.best}, blocks[r.block], query_geodesics));
      hits.back().signature_distance = r.distance;
    }
  if (params.survivors_by != SurvivorSelection::pair_signature) {
    RankingStats distortion_stats;
    for (const RankedShape& r :
         rank_shapes(query_geodesics, blocks, ranking, stats ? &distortion_stats : nullptr)) {
      const ExtremityBlock& block = blocks[r.block];
      if (hit_of_name.contains(block.name)) continue;  // the same search found the same map
      hits.push_back(stage_one_hit(r, block, query_geodesics));
      if (params.survivors_by == SurvivorSelection::both &&
          block.pair_signature.size() == scan_signature.size())
        hits.back().signature_distance = signature_distance(scan_signature, block.pair_signature);
    }
    if (stats) {
      stats->shapes_scanned += distortion_stats.shapes_scanned;
      stats->shapes_abandoned += distortion_stats.shapes_abandoned;
      stats->complete_maps_scored += distortion_stats.complete_maps_scored;
      stats->partial_maps_visited += distortion_stats.partial_maps_visited;
    }
  }
  return hits;
}

std::vector<QueryHit> stage_one_order(std::vector<QueryHit> candidates, const QueryParams& params) {
  const auto by_distortion = [](const QueryHit& a, const QueryHit& b) {
    return ranks_before(a.search_distortion, a.name, b.search_distortion, b.name);
  };
  // NaN (no signature) last.
  const auto by_signature = [](const QueryHit& a, const QueryHit& b) {
    if (std::isnan(a.signature_distance) != std::isnan(b.signature_distance))
      return std::isnan(b.signature_distance);
    if (std::isnan(a.signature_distance)) return a.name < b.name;
    return signature_ranks_before(a.signature_distance, a.name, b.signature_distance, b.name);
  };
  const auto count = static_cast<std::size_t>(stage_one_kept(params));
  if (params.survivors_by != SurvivorSelection::both) {
    if (params.survivors_by == SurvivorSelection::distortion)
      std::sort(candidates.begin(), candidates.end(), by_distortion);
    else
      std::sort(candidates.begin(), candidates.end(), by_signature);
    if (candidates.size() > count) candidates.resize(count);
    return candidates;
  }
  // Each ranking over the candidates holds its own top `count` (a candidate of neither is
  // worse than those in both): taken in turn, each shape once. Shapes without a signature
  // (a store older than version 5) are in the D_iso ranking alone.
  std::vector<std::size_t> signature_order, distortion_order;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    distortion_order.push_back(i);
    if (!std::isnan(candidates[i].signature_distance)) signature_order.push_back(i);
  }
  std::sort(signature_order.begin(), signature_order.end(), [&](std::size_t a, std::size_t b) {
    return by_signature(candidates[a], candidates[b]);
  });
  std::sort(distortion_order.begin(), distortion_order.end(), [&](std::size_t a, std::size_t b) {
    return by_distortion(candidates[a], candidates[b]);
  });
  std::vector<QueryHit> hits;
  std::vector<bool> taken(candidates.size(), false);
  for (std::size_t at = 0; at < candidates.size() && hits.size() < count; ++at)
    for (const std::vector<std::size_t>* order : {&signature_order, &distortion_order}) {
      if (at >= order->size() || hits.size() >= count) continue;
      const std::size_t c = (*order)[at];
      if (taken[c]) continue;
      taken[c] = true;
      hits.push_back(std::move(candidates[c]));
    }
  return hits;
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
  const auto kept = static_cast<std::size_t>(stage_one_kept(params));
  if (hits.size() > kept) hits.resize(kept);
  for (std::size_t r = 0; r < hits.size() && static_cast<int>(r) < params.survivors; ++r)
    hits[r].matched = true;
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

int stage_one_kept(const QueryParams& params) {
  return std::max(params.top, params.survivors);
}

RankingParams ranking_params(const QueryParams& params) {
  RankingParams ranking;
  ranking.extremities = params.match.target_extremities;
  ranking.measure = params.match.measure;
  ranking.top = stage_one_kept(params);
  ranking.max_distortion = params.max_distortion;
  ranking.threads = params.threads;
  ranking.exhaustive = params.exhaustive;
  return ranking;
}

int match_survivors(std::vector<QueryHit>& hits, const ShapeDescriptor& scan_shape,
                    const QueryParams& params, const LabelCounts& stored_labels) {
  // Stage 2 on `threads` workers (each hit is independent): the survivors scored and
  // re-ranked by their stage-2 score (stable, so ties keep the ranking order), the list cut
  // to --top, and the reported survivors matched (at least rerank_count, re-scored with
  // their refined maps). Under isopart's rule the score needs no
  // refined map, so survivors cut from the list are never matched; under the paper's rule
  // (and --no-verify) the score is the match's own, so every survivor is matched first.
  // TBB runs no more threads than the cores, and warns on stderr when an arena asks for more.
  tbb::task_arena workers(std::min(worker_count(params.threads), tbb::info::default_concurrency()));
  // Stage 1's tier: D_iso under the paper's stage 1; the stage-1 rank where two rankings
  // were taken in turn (neither score alone orders them).
  for (std::size_t r = 0; r < hits.size(); ++r) {
    QueryHit& hit = hits[r];
    hit.ordering = {};
    hit.confidence.reset();
    hit.confidence_evidence.reset();
    hit.ordering.stage1_distortion = hit.search_distortion;
    hit.ordering.signature_distance = hit.signature_distance;
    hit.ordering.stage1_rank = static_cast<int>(r);
    hit.ordering.tier_score =
        params.survivors_by == SurvivorSelection::distortion       ? hit.search_distortion
        : params.survivors_by == SurvivorSelection::pair_signature ? hit.signature_distance
                                                                   : static_cast<double>(r);
  }
  const auto for_each_survivor = [&](auto&& work) {
    const auto end =
        std::partition_point(hits.begin(), hits.end(), [](const QueryHit& h) { return h.matched; });
    const auto count = static_cast<std::size_t>(end - hits.begin());
    workers.execute(
        [&] { tbb::parallel_for(std::size_t{0}, count, [&](std::size_t r) { work(hits[r]); }); });
    return end;
  };
  const bool score_first = params.match.verify;
  const auto survivors_end = for_each_survivor([&](QueryHit& hit) {
    if (score_first)
      score_hit(hit, scan_shape, params.match, params.scoring);
    else
      match_hit(hit, scan_shape, params.match, false);
  });
  const auto scored = static_cast<int>(survivors_end - hits.begin());
  const auto by_stage2_score = [](const QueryHit& a, const QueryHit& b) {
    return a.stage2_score < b.stage2_score;
  };
  const auto keep_first = [&](int count) {
    if (static_cast<int>(hits.size()) > count) hits.resize(count);
  };
  std::stable_sort(hits.begin(), survivors_end, by_stage2_score);
  std::vector<SurvivorScore> survivors;
  for (auto hit = hits.begin();
       hit != survivors_end && survivors.size() < static_cast<std::size_t>(confidence_survivors);
       ++hit)
    survivors.push_back({hit->label, hit->ordering.stage2_score});
  if (!score_first) {
    keep_first(params.top);
    return scored;
  }
  // Survivors the scan fits rigidly first (by their residual), so that they are matched.
  const auto fits_rigidly = [](const QueryHit& h) {
    return h.ordering.rigid_residual < rigid_fit_threshold;  // false for NaN
  };
  const auto by_rigid_residual = [](const QueryHit& a, const QueryHit& b) {
    return a.ordering.rigid_residual < b.ordering.rigid_residual;
  };
  std::stable_sort(hits.begin(), std::stable_partition(hits.begin(), survivors_end, fits_rigidly),
                   by_rigid_residual);
  // The reported survivors (and at least the first rerank_count) matched by isopart's
  // matcher; the first rerank_count re-ranked with their refined maps' scores.
  keep_first(std::max(params.top, params.scoring.rerank_count));
  const auto matched_end = for_each_survivor([&](QueryHit& hit) {
    match_hit(hit, scan_shape, params.match, params.scoring.rigid_fit_tier);
  });
  const auto rerank_end = hits.begin() + std::min<std::ptrdiff_t>(params.scoring.rerank_count,
                                                                  matched_end - hits.begin());
  for (auto hit = hits.begin(); hit != rerank_end; ++hit) {
    const MatchResult& map = hit->match;
    const double area =
        area_imbalance(scan_shape, hit->shape.descriptor, map.dense().pairs, map.kappa())
            .value_or(0);
    hit->stage2_score = rerank_score(params.scoring, hit->stage2_score, map.dense().dhat_iso, area,
                                     map.best().chord_imbalance);
    hit->ordering.tier = OrderTier::rerank;
    hit->ordering.tier_score = hit->stage2_score;
    hit->ordering.refined = {map.dense().dhat_iso, area, map.best().chord_imbalance};
  }
  std::stable_sort(hits.begin(), rerank_end, by_stage2_score);
  // The matched hits the scan fits rigidly (their reported maps measured too) ahead of all.
  const auto fitted_end = std::stable_partition(hits.begin(), matched_end, fits_rigidly);
  std::stable_sort(hits.begin(), fitted_end, by_rigid_residual);
  for (auto hit = hits.begin(); hit != fitted_end; ++hit) {
    hit->ordering.tier = OrderTier::rigid_fit;
    hit->ordering.tier_score = hit->ordering.rigid_residual / rigid_fit_threshold;
  }
  fill_confidences(hits, survivors, params.scoring.rerank_count, stored_labels);
  keep_first(params.top);
  return scored;
}

}  // namespace isopart
