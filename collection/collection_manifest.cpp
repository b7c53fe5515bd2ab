// Manifest <-> JSON with the field names fixed by the collection format: the shapes'
// common fields are read leniently once, complete collections then require the rest.
#include "collection_manifest.hpp"

#include <fstream>
#include <stdexcept>

namespace isopart {

namespace {

std::optional<std::string> optional_string(const nlohmann::json& entry, const char* key) {
  const auto it = entry.find(key);
  if (it == entry.end() || it->is_null()) return std::nullopt;
  if (!it->is_string()) throw std::invalid_argument("\"" + std::string(key) + "\" is not a string");
  return it->get<std::string>();
}

std::string required_string(const nlohmann::json& entry, const char* key) {
  std::optional<std::string> value = optional_string(entry, key);
  if (!value) throw std::invalid_argument("a shape has no \"" + std::string(key) + "\"");
  return std::move(*value);
}

const nlohmann::json& shapes_of(const nlohmann::json& manifest) {
  const auto shapes = manifest.find("shapes");
  if (!manifest.is_object() || shapes == manifest.end() || !shapes->is_array())
    throw std::invalid_argument("expected an object with a \"shapes\" array");
  return *shapes;
}

ListedShape listed_shape_from_json(const nlohmann::json& shape) {
  if (!shape.is_object()) throw std::invalid_argument("a \"shapes\" element is not an object");
  ListedShape listed;
  listed.file = optional_string(shape, "file").value_or("");
  if (listed.file.empty()) throw std::invalid_argument("a shape has no \"file\"");
  listed.name = optional_string(shape, "name");
  listed.label = optional_string(shape, "label");
  listed.kind = optional_string(shape, "kind").value_or("");
  return listed;
}

nlohmann::json entry_to_json(const ManifestEntry& e) {
  nlohmann::json j = {{"file", e.file}, {"name", e.name},   {"label", e.label},
                      {"kind", e.kind}, {"scale", e.scale}, {"vertex_count", e.vertex_count}};
  if (!e.family.empty()) j["family"] = e.family;
  if (e.truth_targets) j["truth_targets"] = *e.truth_targets;
  if (e.kind == "complete" || e.kind == "held_out") {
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
    j["scan"] = e.scan;
  }
  return j;
}

ManifestEntry entry_from_json(const nlohmann::json& j) {
  ListedShape listed = listed_shape_from_json(j);
  ManifestEntry e;
  e.file = std::move(listed.file);
  e.name = required_string(j, "name");
  e.label = required_string(j, "label");
  e.kind = std::move(listed.kind);
  e.scale = j.value("scale", 1.0);
  e.vertex_count = j.value("vertex_count", 0);
  e.family = j.value("family", std::string());
  if (j.contains("truth_targets"))
    e.truth_targets = j["truth_targets"].get<std::vector<std::string>>();
  if (e.kind == "complete" || e.kind == "held_out") {
    e.pose = j.value("pose", 0);
    if (j.contains("mirror") && j["mirror"].is_string()) e.mirror = j["mirror"].get<std::string>();
  } else if (e.kind == "partial") {
    e.source = required_string(j, "source");
    e.source_pose = j.value("source_pose", 0);
    e.source_stored = j.value("source_stored", true);
    e.ground_truth = required_string(j, "ground_truth");
    e.area_fraction = j.value("area_fraction", 1.0);
    e.remeshed = j.value("remeshed", false);
    e.holes = j.value("holes", 0);
    e.cut = j.value("cut", std::string());
    e.scan = j.value("scan", std::string("plane_cut"));
  } else {
    throw std::invalid_argument("manifest entry '" + e.name + "': unknown kind '" + e.kind + "'");
  }
  return e;
}

// Parses the file with `parse`, naming the file in every error.
template <typename Parse>
auto parse_manifest_file(const std::filesystem::path& manifest_file, Parse parse) {
  std::ifstream in(manifest_file);
  if (!in) throw std::runtime_error(manifest_file.string() + ": cannot read");
  try {
    return parse(nlohmann::json::parse(in));
  } catch (const std::exception& e) {
    throw std::runtime_error(manifest_file.string() + ": " + e.what());
  }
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
  const nlohmann::json& shapes = shapes_of(json);
  Manifest manifest;
  manifest.generator = json.value("generator", std::string());
  if (json.contains("seed") && json["seed"].is_number_integer())
    manifest.seed = json["seed"].get<std::uint64_t>();
  manifest.parameters = json.value("parameters", nlohmann::json::object());
  for (const auto& entry : shapes) manifest.shapes.push_back(entry_from_json(entry));
  return manifest;
}

void write_manifest(const Manifest& manifest, const std::filesystem::path& folder) {
  const std::filesystem::path path = folder / "manifest.json";
  std::ofstream out(path, std::ios::binary);
  out << to_json(manifest).dump(2) << '\n';
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

Manifest read_manifest(const std::filesystem::path& manifest_file) {
  return parse_manifest_file(manifest_file, manifest_from_json);
}

std::vector<ListedShape> read_listed_shapes(const std::filesystem::path& manifest_file) {
  return parse_manifest_file(manifest_file, [](const nlohmann::json& manifest) {
    std::vector<ListedShape> listed;
    for (const nlohmann::json& shape : shapes_of(manifest))
      listed.push_back(listed_shape_from_json(shape));
    return listed;
  });
}

}  // namespace isopart
