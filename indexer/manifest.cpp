// Reading a collection manifest (format in manifest.hpp).
#include "manifest.hpp"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace isopart {
namespace {

std::optional<std::string> optional_string(const nlohmann::json& entry, const char* key) {
  const auto it = entry.find(key);
  if (it == entry.end() || it->is_null()) return std::nullopt;
  if (!it->is_string()) throw std::invalid_argument(fmt::format("\"{}\" is not a string", key));
  return it->get<std::string>();
}

}  // namespace

std::vector<ManifestEntry> read_manifest(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read", path.string()));
  try {
    const nlohmann::json manifest = nlohmann::json::parse(in);
    const auto shapes = manifest.find("shapes");
    if (!manifest.is_object() || shapes == manifest.end() || !shapes->is_array())
      throw std::invalid_argument("expected an object with a \"shapes\" array");
    std::vector<ManifestEntry> entries;
    for (const nlohmann::json& shape : *shapes) {
      if (!shape.is_object()) throw std::invalid_argument("a \"shapes\" element is not an object");
      ManifestEntry& entry = entries.emplace_back();
      const auto file = optional_string(shape, "file");
      if (!file || file->empty()) throw std::invalid_argument("a shape has no \"file\"");
      entry.file = *file;
      entry.name = optional_string(shape, "name");
      entry.label = optional_string(shape, "label");
      entry.kind = optional_string(shape, "kind").value_or("");
    }
    return entries;
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: {}", path.string(), e.what()));
  }
}

}  // namespace isopart
