// The manifest.json of a collection folder (written by `isopart synth`):
//   {"shapes": [{"file": "relative/path.off", "name": "...", "label": "..."}, ...]}
// "name" and "label" are optional (a null label is no label); "kind" is "complete" or
// "partial" (a query scan, see benchmarks/manifest.hpp); other keys are ignored.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace isopart {

struct ManifestEntry {
  std::string file;  // relative to the manifest's folder
  std::optional<std::string> name;
  std::optional<std::string> label;
  std::string kind;  // empty when absent
};

// Throws std::runtime_error "PATH: reason" for unreadable or malformed manifests.
std::vector<ManifestEntry> read_manifest(const std::filesystem::path& path);

}  // namespace isopart
