// One query against a sharded collection (collection/shard_manifest.hpp), answered by the
// ranks of a RankGroup together, or by this process alone with threads (LocalGroup):
//  1. rank 0 loads and samples the scan once and broadcasts its M x M geodesics;
//  2. every rank scans the extremity blocks of its shards (s mod ranks == rank) with the
//     ranking scan of ranking.hpp, its bound being the least k-th best score of all ranks,
//     exchanged by non-blocking minimum reductions as the scans tighten it;
//  3. the ranks' hits are gathered at rank 0 and merged into the top k (distortion, then
//     name, as one scan orders them); the records of the top R are gathered from the
//     ranks that hold them, and rank 0 runs stage 2 on them (match_survivors).
// The hits are those of run_query over one database holding every shard's shapes.
#pragma once

#include <filesystem>
#include <string>

#include "query_run.hpp"
#include "rank_group.hpp"

namespace isopart {

// What the model of docs/SHARDING.md needs: seconds per phase and bytes per message.
struct ShardedQueryStats {
  int ranks = 1;
  int shards = 0;
  int shards_scanned_here = 0;            // by rank 0
  int bound_exchanges = 0;                // minimum reductions completed by rank 0
  double scan_seconds = 0;                // rank 0's stage-1 scan (its shards), without reading
  double exchange_wait_seconds = 0;       // rank 0: from its own scan's end to every rank's
  double gather_seconds = 0;              // stage-1 hits gathered and merged
  double records_seconds = 0;             // stage-2 records gathered
  std::size_t scan_message_bytes = 0;     // the broadcast query
  std::size_t hits_message_bytes = 0;     // all ranks' stage-1 hits, summed
  std::size_t records_message_bytes = 0;  // the top R records, summed
};

struct ShardedQueryResult {
  QueryResult result;  // complete on rank 0; elsewhere only stored_shapes
  ShardedQueryStats stats;
};

// Throws on every rank alike (GroupFailure, or MeshError and std::runtime_error when
// alone) for a bad manifest, shard or scan, with the message run_query would give.
ShardedQueryResult run_sharded_query(const std::filesystem::path& directory,
                                     const std::string& scan_path, const QueryParams& params,
                                     RankGroup& group);

}  // namespace isopart
