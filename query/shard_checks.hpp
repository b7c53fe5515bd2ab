// What a sharded collection (collection/shard_manifest.hpp) must be for a query to answer
// as one database would: every shard it lists present and no other database beside them,
// the count it recorded equal to the count it lists, every shard's shapes described with
// the manifest's parameters, and each shape in the shard its name hashes to (so that no
// name is in two shards). A query refuses the first problem found; `isopart check
// --shards` reports them all. Each problem is one line naming the file.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "shard_manifest.hpp"
#include "store.hpp"

namespace isopart {

// The shard count shapes are placed by: the recorded one, else (older manifests) the
// number of shards listed.
int placement_shard_count(const ShardManifest& manifest);

// The folder against its manifest, no shard opened: a recorded count other than the
// number listed, listed shards that are missing, databases (*.db) in the folder that are
// not listed.
std::vector<std::string> collection_layout_problems(const std::filesystem::path& directory,
                                                    const ShardManifest& manifest);

// One line per parameter set of shard `shard`'s shapes (Store::parameter_sets) that is
// not the manifest's, with its number of shapes.
std::vector<std::string> shard_parameter_problems(const std::filesystem::path& directory,
                                                  const ShardManifest& manifest, int shard,
                                                  Store& store);

// The shard a shape named `name` belongs in, when it is not `shard`; -1 when it is.
int misplaced_in(const ShardManifest& manifest, int shard, std::string_view name);

// "DIR/shard_002.db: shape 'x' belongs in shard_001.db by its name's hash (...)".
std::string misplaced_shape_problem(const std::filesystem::path& directory,
                                    const ShardManifest& manifest, int shard, std::string_view name,
                                    int shapes_misplaced);

// The file name of shard `shard` (listed, or as new_shard_manifest names it past the list).
std::string shard_file(const ShardManifest& manifest, int shard);

}  // namespace isopart
