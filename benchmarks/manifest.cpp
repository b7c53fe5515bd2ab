// Manifest <-> JSON with the field names fixed by the collection format.
#include "manifest.hpp"

#include <fstream>
#include <stdexcept>

namespace isopart::synth {

namespace {

nlohmann::json entry_to_json(const ManifestEntry& e) {
  nlohmann::json j = {{"file", e.file}, {"name", e.name},   {"label", e.label},
                      {"kind", e.kind}, {"scale", e.scale}, {"vertex_count", e.vertex_count}};
  if (!e.family.empty()) j["family"] = e.family;
  if (e.kind == "complete") {
    j["pose"] = e.pose;
    j["mirror"] = e.mirror.empty() ? nlohmann::json(nullptr) : nlohmann::json(e.mirror);
  } else {
    j["source"] = e.source;
    j["source_pose"] = e.source_pose;
    j["source_stored"] = e.source_stored;
    j["ground_truth"] = e.ground_truth;
    j["area_fraction"] = e.area_fraction;
    j["remeshed"] = e.remeshed;
    j["holes"] = e.holes;
    j["cut"] = e.cut;
  }
  return j;
}

ManifestEntry entry_from_json(const nlohmann::json& j) {
  ManifestEntry e;
  e.file = j.at("file").get<std::string>();
  e.name = j.at("name").get<std::string>();
  e.label = j.at("label").get<std::string>();
  e.kind = j.at("kind").get<std::string>();
  e.scale = j.value("scale", 1.0);
  e.vertex_count = j.value("vertex_count", 0);
  e.family = j.value("family", std::string());
  if (e.kind == "complete") {
    e.pose = j.value("pose", 0);
    if (j.contains("mirror") && j["mirror"].is_string()) e.mirror = j["mirror"].get<std::string>();
  } else if (e.kind == "partial") {
    e.source = j.at("source").get<std::string>();
    e.source_pose = j.value("source_pose", 0);
    e.source_stored = j.value("source_stored", true);
    e.ground_truth = j.at("ground_truth").get<std::string>();
    e.area_fraction = j.value("area_fraction", 1.0);
    e.remeshed = j.value("remeshed", false);
    e.holes = j.value("holes", 0);
    e.cut = j.value("cut", std::string());
  } else {
    throw std::runtime_error("manifest entry '" + e.name + "': unknown kind '" + e.kind + "'");
  }
  return e;
}

}  // namespace

nlohmann::json to_json(const Manifest& manifest) {
  nlohmann::json j = {{"generator", manifest.generator}, {"parameters", manifest.parameters}};
  if (manifest.seed) j["seed"] = *manifest.seed;
  j["shapes"] = nlohmann::json::array();
  for (const auto& entry : manifest.shapes) j["shapes"].push_back(entry_to_json(entry));
  return j;
}

Manifest manifest_from_json(const nlohmann::json& json) {
  Manifest manifest;
  manifest.generator = json.value("generator", std::string());
  if (json.contains("seed") && json["seed"].is_number_integer())
    manifest.seed = json["seed"].get<std::uint64_t>();
  manifest.parameters = json.value("parameters", nlohmann::json::object());
  for (const auto& entry : json.at("shapes")) manifest.shapes.push_back(entry_from_json(entry));
  return manifest;
}

void write_manifest(const Manifest& manifest, const std::filesystem::path& folder) {
  const std::filesystem::path path = folder / "manifest.json";
  std::ofstream out(path, std::ios::binary);
  out << to_json(manifest).dump(2) << '\n';
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

Manifest read_manifest(const std::filesystem::path& manifest_file) {
  std::ifstream in(manifest_file);
  if (!in) throw std::runtime_error(manifest_file.string() + ": cannot read");
  try {
    return manifest_from_json(nlohmann::json::parse(in));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(manifest_file.string() + ": " + e.what());
  }
}

}  // namespace isopart::synth
