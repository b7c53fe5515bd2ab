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

struct DiscoveryRules {
  bool include_partial_scans = false;  // also the "partial" entries of manifests
  // Also manifest entries that resolve outside their manifest's folder (`../x.off`, an
  // absolute path, a symbolic link out of it); refused otherwise.
  bool allow_outside_paths = false;
};

bool has_mesh_extension(const std::filesystem::path& path);

// True when `entry` (a manifest's "file", as written) names a file inside `folder` once
// every symbolic link of it is followed; the parts that do not exist are judged as
// written, so the answer is the same whether the file exists or not.
bool resolves_inside(const std::filesystem::path& folder, const std::string& entry);

// `label`, when given, is the label of every file (it overrides manifests). Names are
// the manifest's or the file name without extension, made unique. A manifest entry that
// resolves outside its folder is an error naming the entry as written (unless allowed),
// whether or not its file exists.
Discovery discover_mesh_files(std::span<const std::string> paths,
                              const std::optional<std::string>& label,
                              const DiscoveryRules& rules = {});

}  // namespace isopart
