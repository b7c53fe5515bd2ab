#include "shard_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "geodesics.hpp"
#include "parameter_sets.hpp"
#include "sharded_index.hpp"

namespace isopart {

int placement_shard_count(const ShardManifest& manifest) {
  return manifest.recorded_shard_count.value_or(manifest.shard_count());
}

std::string shard_file(const ShardManifest& manifest, int shard) {
  return shard < manifest.shard_count() ? manifest.shards[shard] : shard_file_name(shard);
}

std::vector<std::string> collection_layout_problems(const std::filesystem::path& directory,
                                                    const ShardManifest& manifest) {
  namespace fs = std::filesystem;
  std::vector<std::string> problems;
  const fs::path manifest_path = directory / shard_manifest_file;
  if (manifest.recorded_shard_count && *manifest.recorded_shard_count != manifest.shard_count())
    problems.push_back(fmt::format(
        "{}: records {} shards but lists {} (an entry dropped or added since it was written)",
        manifest_path.string(), *manifest.recorded_shard_count, manifest.shard_count()));
  for (const std::string& shard : manifest.shards) {
    std::error_code error;
    if (!fs::is_regular_file(directory / shard, error))
      problems.push_back(fmt::format("{}: listed in {} but missing", (directory / shard).string(),
                                     shard_manifest_file));
  }
  const std::set<std::string> listed(manifest.shards.begin(), manifest.shards.end());
  std::vector<std::string> unlisted;
  std::error_code error;
  for (fs::directory_iterator it(directory, error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    std::error_code ignored;
    if (it->path().extension() == ".db" && it->is_regular_file(ignored) && !listed.contains(name))
      unlisted.push_back(name);
  }
  std::sort(unlisted.begin(), unlisted.end());
  for (const std::string& name : unlisted)
    problems.push_back(
        fmt::format("{}: a database in the collection's folder that {} does not list",
                    (directory / name).string(), shard_manifest_file));
  return problems;
}

std::vector<std::string> shard_parameter_problems(const std::filesystem::path& directory,
                                                  const ShardManifest& manifest, int shard,
                                                  Store& store) {
  std::vector<std::string> problems;
  const SharedIndexingParameters& wanted = manifest.parameters;
  for (const ParameterSetCount& set : store.parameter_sets()) {
    SharedIndexingParameters stored = shared_parameters(set.params);
    stored.algorithm_version = set.algorithm_version;
    if (stored == wanted) continue;
    problems.push_back(fmt::format(
        "{}: {} described with {}, not with the collection's {} ({}); describe them "
        "again with `isopart index --shards {} --force PATH...`",
        (directory / shard_file(manifest, shard)).string(), shape_count_text(set.shapes),
        describe_parameters(set.params, set.algorithm_version),
        describe_parameters(descriptor_params(wanted), wanted.algorithm_version),
        shard_manifest_file, directory.string()));
  }
  return problems;
}

int misplaced_in(const ShardManifest& manifest, int shard, std::string_view name) {
  const int home = shard_of(name, placement_shard_count(manifest));
  return home == shard ? -1 : home;
}

std::string misplaced_shape_problem(const std::filesystem::path& directory,
                                    const ShardManifest& manifest, int shard, std::string_view name,
                                    int shapes_misplaced) {
  const int home = shard_of(name, placement_shard_count(manifest));
  return fmt::format(
      "{}: shape '{}' belongs in {} by its name's hash{} (a shard copied over another, or "
      "renamed?)",
      (directory / shard_file(manifest, shard)).string(), name, shard_file(manifest, home),
      shapes_misplaced > 1
          ? fmt::format("; {} of its shapes belong in other shards", shapes_misplaced)
          : std::string());
}

}  // namespace isopart
