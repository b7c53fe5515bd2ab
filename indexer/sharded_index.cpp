#include "sharded_index.hpp"

#include <fmt/format.h>

#include <chrono>
#include <stdexcept>
#include <vector>

#include "content_hash.hpp"
#include "geodesics.hpp"
#include "store.hpp"

namespace isopart {

int shard_of(std::string_view name, int shard_count) {
  const std::uint64_t hash = fnv1a64(std::span<const char>(name.data(), name.size()));
  return static_cast<int>(hash % static_cast<std::uint64_t>(shard_count));
}

SharedIndexingParameters shared_parameters(const DescriptorParams& params) {
  return {to_string(params.backend),  params.base_vertices,   params.max_samples,
          params.dense_radius_factor, params.sampling_margin, descriptor_algorithm_version};
}

DescriptorParams descriptor_params(const SharedIndexingParameters& parameters) {
  DescriptorParams params;
  params.backend = parse_geodesic_backend(parameters.geodesics);
  params.base_vertices = parameters.base_vertices;
  params.max_samples = parameters.max_samples;
  params.dense_radius_factor = parameters.dense_radius_factor;
  params.sampling_margin = parameters.sampling_margin;
  return params;
}

ShardManifest create_or_open_sharded_collection(const std::filesystem::path& directory,
                                                const DescriptorParams& params, int shard_count) {
  const SharedIndexingParameters wanted = shared_parameters(params);
  if (has_shard_manifest(directory)) {
    ShardManifest manifest = read_shard_manifest(directory);
    // Shapes placed by another count than the one they were placed by would be in two shards.
    if (manifest.recorded_shard_count && *manifest.recorded_shard_count != manifest.shard_count())
      throw std::runtime_error(fmt::format(
          "{}: records {} shards but lists {} (an entry dropped or added since it was written)",
          (directory / shard_manifest_file).string(), *manifest.recorded_shard_count,
          manifest.shard_count()));
    if (manifest.parameters != wanted) {
      const SharedIndexingParameters& q = manifest.parameters;
      throw std::runtime_error(fmt::format(
          "{}: the collection is indexed with --geodesics {} --base-vertices {} --max-samples {} "
          "--radius-factor {} --sampling-margin {} (algorithm {}); every shard shares one set",
          (directory / shard_manifest_file).string(), q.geodesics, q.base_vertices, q.max_samples,
          q.dense_radius_factor, q.sampling_margin, q.algorithm_version));
    }
    return manifest;
  }
  if (shard_count < 1) throw std::invalid_argument("a sharded collection needs at least 1 shard");
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error)
    throw std::runtime_error(
        fmt::format("{}: cannot create folder ({})", directory.string(), error.message()));
  ShardManifest manifest = new_shard_manifest(shard_count, wanted);
  // The shards first, the manifest last: a collection is a collection once it is complete.
  for (const std::string& shard : manifest.shards) Store::open((directory / shard).string());
  write_shard_manifest(manifest, directory);
  return manifest;
}

IndexSummary index_sharded(const std::filesystem::path& directory, const ShardManifest& manifest,
                           std::span<const std::string> paths,
                           const std::optional<std::string>& label, const IndexOptions& options,
                           const ShardedIndexPart& part, const IndexCallbacks& callbacks) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const Discovery discovery = discover_mesh_files(
      paths, label, {options.include_partial_scans, options.allow_outside_paths});
  IndexSummary summary;
  if (part.rank == 0) {
    if (callbacks.on_note)
      for (const std::string& note : discovery.notes) callbacks.on_note(note);
    for (const std::string& error : discovery.errors) {
      FileOutcome& outcome = summary.files.emplace_back();
      outcome.path = error.substr(0, error.find(": "));
      outcome.status = FileStatus::failed;
      outcome.error = error;
      if (callbacks.on_file) callbacks.on_file(outcome);
    }
    summary.total = summary.failed = static_cast<int>(summary.files.size());
  }

  const int shard_count = manifest.shard_count();
  std::vector<std::vector<IndexEntry>> by_shard(shard_count);
  int mine = 0;
  for (const IndexEntry& entry : discovery.entries) {
    const int s = shard_of(entry.name, shard_count);
    if (s % part.ranks != part.rank) continue;
    by_shard[s].push_back(entry);
    ++mine;
  }
  summary.total += mine;

  // A shape found in another shard than its name's (a shard copied over another) would be
  // skipped as stored and stay in two shards: refused before anything is written.
  for (int s = part.rank; s < shard_count; s += part.ranks) {
    Store store = Store::open((directory / manifest.shards[s]).string(),
                              {.create_if_missing = false, .read_only = true});
    for (const ShapeSummary& shape : store.list())
      if (const int home = shard_of(shape.name, shard_count); home != s)
        throw std::runtime_error(fmt::format(
            "{}: shape '{}' belongs in {} by its name's hash (a shard copied over another, or "
            "renamed?); nothing indexed; `isopart check --shards {}` lists every problem",
            store.path(), shape.name, manifest.shards[home], directory.string()));
  }

  int done_before = 0;
  int finished = 0;  // this rank's entries indexed, skipped or failed
  for (int s = part.rank; s < shard_count; s += part.ranks) {
    if (by_shard[s].empty()) continue;
    const int entries = static_cast<int>(by_shard[s].size());
    if (options.stop && options.stop->load()) break;
    Store store = Store::open((directory / manifest.shards[s]).string(),
                              {.create_if_missing = false, .read_only = false});
    IndexCallbacks shard_callbacks = callbacks;
    if (callbacks.on_progress)
      shard_callbacks.on_progress = [&](const IndexProgress& progress) {
        callbacks.on_progress({done_before + progress.done, mine, elapsed()});
      };
    const IndexSummary shard = index_entries(store, by_shard[s], options, shard_callbacks);
    done_before += entries;
    summary.indexed += shard.indexed;
    summary.skipped += shard.skipped;
    summary.failed += shard.failed;
    finished += shard.indexed + shard.skipped + shard.failed;
    summary.workers_abandoned = summary.workers_abandoned || shard.workers_abandoned;
    summary.vertices_indexed += shard.vertices_indexed;
    summary.stage_totals.hash += shard.stage_totals.hash;
    summary.stage_totals.load += shard.stage_totals.load;
    summary.stage_totals.describe += shard.stage_totals.describe;
    summary.stage_totals.write += shard.stage_totals.write;
    summary.files.insert(summary.files.end(), shard.files.begin(), shard.files.end());

    record_run(store, shard, options, callbacks);
    if (shard.workers_abandoned) break;  // the process is about to end
  }
  summary.not_started = mine - finished;
  summary.interrupted = summary.not_started > 0;
  summary.seconds = elapsed();
  return summary;
}

}  // namespace isopart
