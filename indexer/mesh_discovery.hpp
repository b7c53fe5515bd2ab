// Finding the mesh files to index: explicit files (named and labelled by the nearest
// manifest.json above them that lists them), folders scanned recursively for
// .off .obj .ply .stl (sorted), and folders with a manifest.json, which lists the files,
// names and labels of that folder's collection instead (its partial scans, the queries,
// left out unless asked for).
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace isopart {

struct IndexEntry {
  std::string path;                  // as found (relative when given so): for messages and IO
  std::string absolute_path;         // lexically normal absolute path: what the database keeps
  std::string name;                  // unique within a batch once make_names_unique ran
  std::optional<std::string> label;  // absent: none given (a stored label is kept)
};

struct Discovery {
  std::vector<IndexEntry> entries;
  std::vector<std::string> errors;  // "PATH: reason", one per path that cannot be indexed
  std::vector<std::string> notes;   // renamed duplicates, repeated files
};

bool has_mesh_extension(const std::filesystem::path& path);

// `label`, when given, is the label of every file (it overrides manifests). Names are
// the manifest's or the file name without extension, made unique.
Discovery discover_mesh_files(std::span<const std::string> paths,
                              const std::optional<std::string>& label,
                              bool include_partial_scans = false);

}  // namespace isopart
