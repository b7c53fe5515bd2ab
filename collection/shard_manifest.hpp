// A sharded collection: a folder of ordinary isopart databases (each usable alone with
// every command) and DIR/shards.json naming them with the indexing parameters they share.
//   {"format": "isopart-shards", "version": 1, "shard_count": 8,
//    "shards": ["shard_000.db", ...],
//    "parameters": {"geodesics": "heat", "base_vertices": 32, "max_samples": 400,
//                   "dense_radius_factor": 0.17, "sampling_margin": 0.8,
//                   "algorithm_version": 2}}
// Shard file names are relative to DIR. The shard count is fixed when the collection is
// created: a shape's shard is a function of its name and that count alone. "shard_count"
// repeats the length of "shards" so that a dropped or added entry can be told; manifests
// written before it was recorded lack it and are read all the same.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace isopart {

// The descriptor parameters every shard is indexed with (the engine's DescriptorParams,
// spelled in JSON terms: the collection format knows nothing of the engine).
struct SharedIndexingParameters {
  std::string geodesics = "heat";
  int base_vertices = 0;
  int max_samples = 0;
  double dense_radius_factor = 0;
  double sampling_margin = 0;
  int algorithm_version = 0;

  bool operator==(const SharedIndexingParameters&) const = default;
};

struct ShardManifest {
  std::vector<std::string> shards;  // file names in DIR, shard s at index s
  SharedIndexingParameters parameters;
  // The count written when the collection was created; absent in older manifests.
  std::optional<int> recorded_shard_count;

  int shard_count() const { return static_cast<int>(shards.size()); }
};

inline constexpr const char* shard_manifest_file = "shards.json";

// "shard_007.db" for s = 7.
std::string shard_file_name(int shard);

// A manifest of `count` shards named by shard_file_name.
ShardManifest new_shard_manifest(int count, const SharedIndexingParameters& parameters);

bool has_shard_manifest(const std::filesystem::path& directory);

// Throws std::runtime_error "DIR/shards.json: reason" for a missing, unreadable or
// malformed manifest (shard names must be plain file names, unique, at least one; a
// recorded count at least 1).
ShardManifest read_shard_manifest(const std::filesystem::path& directory);
// The same for the manifest's text; `path` names it in messages.
ShardManifest shard_manifest_from_text(std::string_view text, const std::filesystem::path& path);

// Writes DIR/shards.json through a temporary file and a rename, so that a reader sees the
// old manifest or the new one, never half of one.
void write_shard_manifest(const ShardManifest& manifest, const std::filesystem::path& directory);

}  // namespace isopart
