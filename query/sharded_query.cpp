#include "sharded_query.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <map>
#include <thread>

#include "shard_checks.hpp"
#include "shard_manifest.hpp"
#include "sharded_index.hpp"
#include "sharded_wire.hpp"
#include "stopwatch.hpp"

namespace isopart {
namespace {

using Clock = std::chrono::steady_clock;

// Pause between polls of a pending bound exchange: long enough not to steal a core from
// the scans on a shared machine, short against a scan of thousands of shapes.
constexpr auto exchange_poll = std::chrono::microseconds(250);

std::string failure_text(const std::exception& e) {
  return e.what();
}

// The shards of this rank, opened read-only, with their shapes' extremity blocks.
struct LocalShards {
  std::vector<Store> stores;
  std::vector<ExtremityBlock> blocks;
  std::vector<int> store_of_block;
  long long shapes = 0;
  LabelCounts labels;  // of every shape of these shards, whatever the query's --label
  double read_seconds = 0;
};

// Refuses, naming the file and the way to see every problem, what would make the answer
// differ from one database's (shard_checks.hpp).
[[noreturn]] void refuse_collection(const std::filesystem::path& directory,
                                    const std::string& problem) {
  throw std::runtime_error(fmt::format("{}; `isopart check --shards {}` lists every problem",
                                       problem, directory.string()));
}

// Every rank checks the folder against the manifest (no shard opened), then its own
// shards' parameters and each of their shapes' placement as it reads their blocks.
LocalShards open_local_shards(const std::filesystem::path& directory, const ShardManifest& manifest,
                              const QueryParams& params, const RankGroup& group) {
  const std::vector<std::string> layout = collection_layout_problems(directory, manifest);
  if (!layout.empty()) refuse_collection(directory, layout.front());
  LocalShards local;
  std::vector<int> shard_of_store;
  for (int s = group.rank(); s < manifest.shard_count(); s += group.size()) {
    local.stores.push_back(Store::open((directory / manifest.shards[s]).string(),
                                       {.create_if_missing = false, .read_only = true}));
    const std::vector<std::string> parameters =
        shard_parameter_problems(directory, manifest, s, local.stores.back());
    if (!parameters.empty()) refuse_collection(directory, parameters.front());
    local.shapes += local.stores.back().shape_count();
    shard_of_store.push_back(s);
  }
  const auto start = Clock::now();
  for (std::size_t i = 0; i < local.stores.size(); ++i) {
    std::string first_misplaced;
    int misplaced = 0;
    local.stores[i].scan_extremities(
        params.match.target_extremities, [&](const ExtremityBlock& block) {
          if (misplaced_in(manifest, shard_of_store[i], block.name) >= 0) {
            if (misplaced++ == 0) first_misplaced = block.name;
            return;
          }
          ++local.labels[block.label];
          if (params.label && block.label != *params.label) return;
          local.blocks.push_back(block);
          local.store_of_block.push_back(static_cast<int>(i));
        });
    if (misplaced > 0)
      refuse_collection(directory, misplaced_shape_problem(directory, manifest, shard_of_store[i],
                                                           first_misplaced, misplaced));
  }
  local.read_seconds = seconds_since(start);
  return local;
}

long long sum_over_ranks(RankGroup& group, long long value) {
  WireWriter out;
  out.put_int(value);
  long long total = 0;
  for (const Message& m : group.gather(out.message(), 0)) total += WireReader(m).get_int();
  WireWriter sum;
  sum.put_int(total);
  group.broadcast(sum.message(), 0);
  return WireReader(sum.message()).get_int();
}

// Every rank's label counts summed at `root` (other ranks get theirs back unchanged).
LabelCounts label_counts_at_root(RankGroup& group, const LabelCounts& local, int root) {
  WireWriter out;
  out.put_int(static_cast<std::int64_t>(local.size()));
  for (const auto& [label, count] : local) {
    out.put_string(label);
    out.put_int(count);
  }
  if (group.rank() != root) {
    group.gather(out.message(), root);
    return local;
  }
  LabelCounts total;
  for (const Message& m : group.gather(out.message(), root)) {
    WireReader in(m);
    for (std::int64_t n = in.get_int(); n > 0; --n) {
      std::string label = in.get_string();
      total[label] += static_cast<int>(in.get_int());
    }
  }
  return total;
}

// Stage 1 on this rank's blocks; with other ranks, the bound is exchanged while the scan
// runs (this thread exchanges, a second one scans).
std::vector<RankedShape> scan_with_shared_bound(const Eigen::MatrixXd& query_geodesics,
                                                const std::vector<ExtremityBlock>& blocks,
                                                RankingParams ranking, RankGroup& group,
                                                RankingStats& stats, ShardedQueryStats& report,
                                                std::optional<std::string>& failure) {
  if (group.size() == 1 || ranking.exhaustive) {
    const auto start = Clock::now();
    try {
      std::vector<RankedShape> ranked = rank_shapes(query_geodesics, blocks, ranking, &stats);
      report.scan_seconds = seconds_since(start);
      return ranked;
    } catch (const std::exception& e) {
      failure = failure_text(e);
      return {};
    }
  }
  ExternalBound external;
  ranking.external = &external;
  std::atomic<bool> scanning{true};
  std::vector<RankedShape> ranked;
  std::optional<std::string> scan_failure;
  const auto start = Clock::now();
  Clock::time_point scan_end;
  std::thread scanner([&] {
    try {
      ranked = rank_shapes(query_geodesics, blocks, ranking, &stats);
    } catch (const std::exception& e) {
      scan_failure = failure_text(e);
    }
    scan_end = Clock::now();
    scanning.store(false);
  });
  // Each round: every rank offers its own k-th best and whether it still scans; the
  // minimum is the bound for all, and a round in which no rank scans ends the exchange.
  while (true) {
    const bool done_here = !scanning.load();
    const double own = external.own.load();
    std::unique_ptr<PendingMinimum> pending = group.start_minimum({own, done_here ? 0.0 : -1.0});
    while (!pending->test()) std::this_thread::sleep_for(exchange_poll);
    const std::vector<double>& minimum = pending->values();
    if (minimum[0] < external.outside.load()) external.outside.store(minimum[0]);
    ++report.bound_exchanges;
    if (minimum[1] == 0.0) break;
  }
  scanner.join();
  report.scan_seconds = std::chrono::duration<double>(scan_end - start).count();
  report.exchange_wait_seconds = seconds_since(scan_end);
  failure = scan_failure;
  return ranked;
}

// What every rank needs of the scan for stage 1.
struct SharedScan {
  Eigen::MatrixXd geodesics;     // M x M
  std::vector<float> signature;  // its pair signature
};

// Rank 0 prepares the scan once; every rank receives its M x M geodesics and signature.
SharedScan share_scan(const std::string& scan_path, const ShardManifest& manifest,
                      const QueryParams& params, RankGroup& group, QueryResult& result,
                      ShardedQueryStats& report) {
  const int m = params.match.source_samples;
  std::optional<std::string> failure;
  Message scan_message;
  if (group.rank() == 0) {
    try {
      PreparedScan scan = prepare_scan(scan_path, descriptor_params(manifest.parameters), m);
      result.timings.preparation = scan.seconds;
      result.scan = std::move(scan.scan);
      result.scan_shape = std::move(scan.shape);
      WireWriter writer;
      writer.put_matrix(result.scan_shape.samples.geodesics.topLeftCorner(m, m));
      const std::vector<float> signature = scan_pair_signature(result.scan_shape, params);
      writer.put_doubles(std::vector<double>(signature.begin(), signature.end()));
      scan_message = std::move(writer.message());
    } catch (const std::exception& e) {
      failure = failure_text(e);
    }
  }
  agree(group, failure);
  group.broadcast(scan_message, 0);
  report.scan_message_bytes = scan_message.size();
  WireReader in(scan_message);
  SharedScan shared;
  shared.geodesics = in.get_matrix();
  const std::vector<double> signature = in.get_doubles();
  shared.signature.assign(signature.begin(), signature.end());
  return shared;
}

// Every rank's stage-1 hits (and scan counts) to rank 0, merged there in rank order and cut
// to the stage-1 survivors as one scan over every shard would give them. Returns, on rank 0,
// the request for the survivors' records: each survivor's name after its owner's rank.
Message gather_hits(const std::vector<QueryHit>& hits, const RankingStats& stats,
                    const QueryParams& params, RankGroup& group, QueryResult& result,
                    ShardedQueryStats& report) {
  WireWriter hits_out;
  hits_out.put_int(stats.shapes_scanned);
  hits_out.put_int(stats.shapes_abandoned);
  hits_out.put_int(stats.complete_maps_scored);
  hits_out.put_int(stats.partial_maps_visited);
  hits_out.put_int(static_cast<std::int64_t>(hits.size()));
  for (const QueryHit& hit : hits) {
    hits_out.put_string(hit.name);
    hits_out.put_string(hit.label);
    hits_out.put_double(hit.search_distortion);
    hits_out.put_ints(hit.best.target_of);
    hits_out.put_double(hit.kappa);
    hits_out.put_double(hit.signature_distance);
  }
  const std::vector<Message> all_hits = group.gather(hits_out.message(), 0);
  if (group.rank() != 0) return {};
  std::vector<std::pair<QueryHit, int>> merged;  // each hit with its owner's rank
  for (int r = 0; r < group.size(); ++r) {
    report.hits_message_bytes += all_hits[r].size();
    WireReader in(all_hits[r]);
    result.ranking_stats.shapes_scanned += static_cast<int>(in.get_int());
    result.ranking_stats.shapes_abandoned += static_cast<int>(in.get_int());
    result.ranking_stats.complete_maps_scored += in.get_int();
    result.ranking_stats.partial_maps_visited += in.get_int();
    const std::int64_t count = in.get_int();
    for (std::int64_t i = 0; i < count; ++i) {
      QueryHit hit;
      hit.name = in.get_string();
      hit.label = in.get_string();
      hit.search_distortion = in.get_double();
      hit.best.target_of = in.get_ints();
      hit.best.distortion = hit.search_distortion;
      hit.kappa = in.get_double();
      hit.signature_distance = in.get_double();
      merged.emplace_back(std::move(hit), r);
    }
  }
  std::map<std::string, int, std::less<>> owner_of_name;
  std::vector<QueryHit> candidates;
  for (auto& [hit, owner] : merged) {
    owner_of_name.emplace(hit.name, owner);
    candidates.push_back(std::move(hit));
  }
  result.hits = stage_one_order(std::move(candidates), params);
  WireWriter request;
  mark_survivors(result.hits, params);
  for (const QueryHit& hit : result.hits)
    if (hit.matched) {
      request.put_int(owner_of_name.at(hit.name));
      request.put_string(hit.name);
    }
  return std::move(request.message());
}

// The records of the survivors, read by the ranks holding them and gathered at rank 0.
void gather_records(Message& wanted, LocalShards& local, RankGroup& group, QueryResult& result,
                    ShardedQueryStats& report) {
  std::optional<std::string> failure;
  group.broadcast(wanted, 0);
  WireWriter records_out;
  try {
    std::map<std::string, int, std::less<>> store_of_name;
    for (std::size_t b = 0; b < local.blocks.size(); ++b)
      store_of_name.emplace(local.blocks[b].name, local.store_of_block[b]);
    WireReader request(wanted);
    while (!request.at_end()) {
      const int owner = static_cast<int>(request.get_int());
      const std::string name = request.get_string();
      if (owner != group.rank()) continue;
      put_stored_shape(records_out, survivor_record(local.stores[store_of_name.at(name)], name));
    }
  } catch (const std::exception& e) {
    failure = failure_text(e);
  }
  agree(group, failure);
  const std::vector<Message> records = group.gather(records_out.message(), 0);
  if (group.rank() != 0) return;
  std::map<std::string, StoredShape, std::less<>> by_name;
  for (const Message& m : records) {
    report.records_message_bytes += m.size();
    WireReader in(m);
    while (!in.at_end()) {
      StoredShape shape = get_stored_shape(in);
      std::string name = shape.name;
      by_name.emplace(std::move(name), std::move(shape));
    }
  }
  for (QueryHit& hit : result.hits)
    if (hit.matched) attach_record(hit, std::move(by_name.at(hit.name)));
}

}  // namespace

ShardedQueryResult run_sharded_query(const std::filesystem::path& directory,
                                     const std::string& scan_path, const QueryParams& params,
                                     RankGroup& group) {
  ShardedQueryResult out;
  QueryResult& result = out.result;
  ShardedQueryStats& report = out.stats;
  report.ranks = group.size();
  const bool root = group.rank() == 0;

  // The manifest and this rank's shards.
  std::optional<std::string> failure;
  ShardManifest manifest;
  LocalShards local;
  try {
    manifest = read_shard_manifest(directory);
    local = open_local_shards(directory, manifest, params, group);
  } catch (const std::exception& e) {
    failure = failure_text(e);
  }
  agree(group, failure);
  report.shards = manifest.shard_count();
  report.shards_scanned_here = static_cast<int>(local.stores.size());
  result.stored_shapes = static_cast<int>(sum_over_ranks(group, local.shapes));
  const LabelCounts stored_labels = label_counts_at_root(group, local.labels, 0);
  if (result.stored_shapes == 0)
    throw GroupFailure(root ? fmt::format("{}: no shapes stored in its {} shards (run `isopart "
                                          "index --shards` first)",
                                          directory.string(), manifest.shard_count())
                            : std::string(),
                       root);
  const SharedScan scan = share_scan(scan_path, manifest, params, group, result, report);

  // Stage 1 on every rank (by least distortion alone: the bound shared); the hits merged at
  // rank 0. Each rank's own top k by each score holds every shape of the combined top k.
  const auto ranking_start = Clock::now();
  result.timings.ranking_read = local.read_seconds;
  RankingStats stats;
  std::vector<QueryHit> hits;
  if (params.survivors_by != SurvivorSelection::distortion) {
    const auto start = Clock::now();
    try {
      hits = stage_one_candidates(scan.geodesics, scan.signature, local.blocks, params, &stats);
    } catch (const std::exception& e) {
      failure = failure_text(e);
    }
    report.scan_seconds = seconds_since(start);
  } else {
    for (const RankedShape& r : scan_with_shared_bound(
             scan.geodesics, local.blocks, ranking_params(params), group, stats, report, failure))
      hits.push_back(stage_one_hit(r, local.blocks[r.block], scan.geodesics));
  }
  agree(group, failure);
  auto start = Clock::now();
  Message wanted = gather_hits(hits, stats, params, group, result, report);
  result.timings.ranking_search = seconds_since(ranking_start);
  report.gather_seconds = seconds_since(start);

  // The survivors' records gathered, and stage 2 on rank 0 as run_query runs it.
  start = Clock::now();
  gather_records(wanted, local, group, result, report);
  if (root) {
    report.records_seconds = seconds_since(start);
    result.survivors_matched =
        match_survivors(result.hits, result.scan_shape, params, stored_labels);
    result.timings.stage2 = seconds_since(start);
  }
  return out;
}

}  // namespace isopart
