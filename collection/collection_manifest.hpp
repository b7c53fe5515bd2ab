// The manifest.json of a shape collection folder, read and written here for the indexer
// and the benchmarks (`isopart synth`, the TOSCA/SCAPE-style folder reader). Paths in it
// are relative to the folder holding the manifest.
//   {"generator": "...", "seed": 5, "parameters": {...},
//    "shapes": [{"file": "relative/path.off", "name": "...", "label": "...",
//                "kind": "complete", "held_out" (a complete shape kept out of the
//                store, a source of class queries) or "partial" (a query scan), ...},
//               ...]}
// Every manifest gives each shape a non-empty "file"; hand-written ones may leave out the
// rest (a null label is no label) and other keys are ignored. Manifests of complete
// collections (as synth writes) give every field of ManifestEntry.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace isopart {

// What any manifest says of a shape: all the indexer needs.
struct ListedShape {
  std::string file;  // relative to the manifest's folder
  std::optional<std::string> name;
  std::optional<std::string> label;
  std::string kind;  // empty when absent
};

// A shape of a complete collection.
struct ManifestEntry {
  std::string file;   // relative path of the mesh
  std::string name;   // file stem
  std::string label;  // class name
  std::string kind;   // "complete", "held_out" (not to be stored) or "partial"
  double scale = 1;   // uniform factor applied (1 for completes)
  int vertex_count = 0;
  std::string family;  // synth: classes differing only in proportions share it; else empty
  // The complete shapes (held out or not) whose vertex ids a partial's ground truth, or a
  // complete's own vertex ids, hold for; an empty list: none. Absent: every complete of
  // the label (synth's classes share connectivity); written only when present.
  std::optional<std::vector<std::string>> truth_targets;

  // Completes and held-out shapes.
  int pose = 0;
  std::string mirror;  // relative path of the class' mirror map; empty when unknown

  // Partials.
  std::string source;         // name of the complete shape (pose) it was cut from
  int source_pose = 0;        // that shape's pose number
  bool source_stored = true;  // false: that pose is not in the collection
  std::string ground_truth;   // relative path: line i = source vertex id of vertex i
  double area_fraction = 1;   // kept area / area of the source
  bool remeshed = false;
  int holes = 0;
  std::string cut;  // how it was cut
  // What kind of partial: "plane_cut" (cut by planes or balls from the whole surface;
  // also what a manifest without the field means) or "range_scan" (the surface seen
  // from one viewpoint, with self-occlusion holes).
  std::string scan = "plane_cut";
};

struct Manifest {
  std::string generator;              // "isopart synth" or "isopart folder reader"
  std::optional<std::uint64_t> seed;  // synth only
  nlohmann::json parameters = nlohmann::json::object();  // how it was made
  std::vector<ManifestEntry> shapes;
};

nlohmann::json to_json(const Manifest& manifest);
// Throws std::invalid_argument or nlohmann::json::exception on a missing or mistyped field.
Manifest manifest_from_json(const nlohmann::json& json);

// Writes folder/manifest.json (2-space indented, keys sorted, trailing newline).
void write_manifest(const Manifest& manifest, const std::filesystem::path& folder);

// Both throw std::runtime_error "PATH: reason" for unreadable or malformed manifests;
// read_manifest also for ones that lack a field of a complete collection.
Manifest read_manifest(const std::filesystem::path& manifest_file);
std::vector<ListedShape> read_listed_shapes(const std::filesystem::path& manifest_file);

}  // namespace isopart
