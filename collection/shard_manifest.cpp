#include "shard_manifest.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

namespace isopart {
namespace {

constexpr const char* format_name = "isopart-shards";
constexpr int format_version = 1;

bool plain_file_name(const std::string& name) {
  return !name.empty() && name != "." && name != ".." &&
         name.find_first_of("/\\") == std::string::npos && name.find('\0') == std::string::npos;
}

}  // namespace

std::string shard_file_name(int shard) {
  return fmt::format("shard_{:03d}.db", shard);
}

ShardManifest new_shard_manifest(int count, const SharedIndexingParameters& parameters) {
  ShardManifest manifest;
  for (int s = 0; s < count; ++s) manifest.shards.push_back(shard_file_name(s));
  manifest.parameters = parameters;
  manifest.recorded_shard_count = count;
  return manifest;
}

bool has_shard_manifest(const std::filesystem::path& directory) {
  std::error_code ignored;
  return std::filesystem::is_regular_file(directory / shard_manifest_file, ignored);
}

ShardManifest read_shard_manifest(const std::filesystem::path& directory) {
  const std::filesystem::path path = directory / shard_manifest_file;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot read (not a sharded collection?)");
  std::stringstream text;
  text << in.rdbuf();
  return shard_manifest_from_text(text.str(), path);
}

ShardManifest shard_manifest_from_text(std::string_view text, const std::filesystem::path& path) {
  try {
    const nlohmann::json json = nlohmann::json::parse(text);
    if (!json.is_object()) throw std::invalid_argument("not a JSON object");
    if (json.at("format").get<std::string>() != format_name)
      throw std::invalid_argument(fmt::format("format is not \"{}\"", format_name));
    const int version = json.at("version").get<int>();
    if (version != format_version)
      throw std::invalid_argument(
          fmt::format("version {} (this build reads version {})", version, format_version));
    ShardManifest manifest;
    if (json.contains("shard_count")) {
      const int count = json.at("shard_count").get<int>();
      if (count < 1) throw std::invalid_argument(fmt::format("shard_count {}", count));
      manifest.recorded_shard_count = count;
    }
    manifest.shards = json.at("shards").get<std::vector<std::string>>();
    if (manifest.shards.empty()) throw std::invalid_argument("no shards listed");
    std::set<std::string> seen;
    for (const std::string& shard : manifest.shards) {
      if (!plain_file_name(shard))
        throw std::invalid_argument(fmt::format("shard '{}' is not a plain file name", shard));
      if (!seen.insert(shard).second)
        throw std::invalid_argument(fmt::format("shard '{}' listed twice", shard));
    }
    const nlohmann::json& p = json.at("parameters");
    SharedIndexingParameters& q = manifest.parameters;
    q.geodesics = p.at("geodesics").get<std::string>();
    q.base_vertices = p.at("base_vertices").get<int>();
    q.max_samples = p.at("max_samples").get<int>();
    q.dense_radius_factor = p.at("dense_radius_factor").get<double>();
    q.sampling_margin = p.at("sampling_margin").get<double>();
    q.algorithm_version = p.at("algorithm_version").get<int>();
    return manifest;
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: malformed: {}", path.string(), e.what()));
  }
}

void write_shard_manifest(const ShardManifest& manifest, const std::filesystem::path& directory) {
  const SharedIndexingParameters& q = manifest.parameters;
  nlohmann::json json = {{"format", format_name},
                         {"version", format_version},
                         {"shards", manifest.shards},
                         {"parameters",
                          {{"geodesics", q.geodesics},
                           {"base_vertices", q.base_vertices},
                           {"max_samples", q.max_samples},
                           {"dense_radius_factor", q.dense_radius_factor},
                           {"sampling_margin", q.sampling_margin},
                           {"algorithm_version", q.algorithm_version}}}};
  if (manifest.recorded_shard_count) json["shard_count"] = *manifest.recorded_shard_count;
  const std::filesystem::path path = directory / shard_manifest_file;
  const std::filesystem::path temporary =
      directory / fmt::format(".{}.{}.tmp", shard_manifest_file, getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << json.dump(2) << '\n';
    out.flush();
    if (!out) throw std::runtime_error(temporary.string() + ": cannot write");
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    throw std::runtime_error(fmt::format("{}: cannot write ({})", path.string(), error.message()));
  }
}

}  // namespace isopart
