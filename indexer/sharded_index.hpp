// Indexing into a sharded collection (collection/shard_manifest.hpp): every shape goes to
// the shard its name hashes to, so that a rerun finds it where it left it and a shape
// never lives in two shards; one process (an MPI rank, or the only process) indexes the
// shards s with s mod ranks == rank, each with index_entries and its crash safety.
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "index_run.hpp"
#include "shape_descriptor.hpp"
#include "shard_manifest.hpp"

namespace isopart {

// FNV-1a 64 of the name, modulo the shard count. Part of the on-disk format: never change.
int shard_of(std::string_view name, int shard_count);

SharedIndexingParameters shared_parameters(const DescriptorParams& params);
DescriptorParams descriptor_params(const SharedIndexingParameters& parameters);

// Creates DIR, its manifest and every (empty, migrated) shard database when DIR has no
// manifest; otherwise reads the manifest and checks that `params` are the ones it names
// and that it lists the number of shards it records.
// `shard_count` is used only when creating. Throws std::runtime_error naming the file.
ShardManifest create_or_open_sharded_collection(const std::filesystem::path& directory,
                                                const DescriptorParams& params, int shard_count);

struct ShardedIndexPart {
  int rank = 0;  // this process's share: shards s with s % ranks == rank
  int ranks = 1;
};

// Discovers `paths` (as index_paths does; discovery errors are counted by rank 0 only),
// then indexes this rank's entries shard by shard, recording one run in each shard.
// Per-shard progress is reported as progress over this rank's entries. Throws
// std::runtime_error, nothing written, when one of this rank's shards holds a shape whose
// name belongs in another shard.
IndexSummary index_sharded(const std::filesystem::path& directory, const ShardManifest& manifest,
                           std::span<const std::string> paths,
                           const std::optional<std::string>& label, const IndexOptions& options,
                           const ShardedIndexPart& part, const IndexCallbacks& callbacks = {});

}  // namespace isopart
