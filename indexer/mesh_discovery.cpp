// Discovery of mesh files from command-line paths (rules in mesh_discovery.hpp).
#include "mesh_discovery.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <stdexcept>

#include "collection_manifest.hpp"
#include "shape_naming.hpp"

namespace isopart {
namespace {

namespace fs = std::filesystem;

constexpr const char* manifest_file_name = "manifest.json";

struct Scan {
  const std::optional<std::string>& label;
  const DiscoveryRules& rules;
  Discovery& discovery;
  // The shapes listed by each manifest read so far, by folder (empty when unreadable).
  std::map<fs::path, std::vector<ListedShape>> manifests = {};
};

void add_file(Scan& scan, const fs::path& path, std::optional<std::string> name,
              std::optional<std::string> label) {
  IndexEntry& entry = scan.discovery.entries.emplace_back();
  entry.path = path.lexically_normal().string();
  entry.absolute_path = fs::absolute(path).lexically_normal().string();
  entry.name = name.value_or(path.stem().string());
  entry.label = scan.label ? scan.label : std::move(label);
}

void add_manifest(Scan& scan, const fs::path& folder) {
  std::vector<ListedShape> listed;
  try {
    listed = read_listed_shapes(folder / manifest_file_name);
  } catch (const std::exception& e) {
    scan.discovery.errors.push_back(e.what());
    return;
  }
  int partial_scans = 0, held_out = 0;
  for (ListedShape& shape : listed) {
    if (shape.kind == "partial" && !scan.rules.include_partial_scans) {
      ++partial_scans;
      continue;
    }
    if (shape.kind == "held_out") {
      ++held_out;
      continue;
    }
    if (!scan.rules.allow_outside_paths && !resolves_inside(folder, shape.file)) {
      scan.discovery.errors.push_back(fmt::format(
          "{}: entry \"{}\" resolves outside the manifest's folder: refused (index with "
          "--allow-outside-paths to accept it)",
          (folder / manifest_file_name).string(), shape.file));
      continue;
    }
    const fs::path path = folder / shape.file;
    if (!fs::is_regular_file(path)) {
      scan.discovery.errors.push_back(fmt::format("{}: listed in {} but not found",
                                                  path.lexically_normal().string(),
                                                  (folder / manifest_file_name).string()));
      continue;
    }
    add_file(scan, path, std::move(shape.name), std::move(shape.label));
  }
  if (partial_scans > 0)
    scan.discovery.notes.push_back(fmt::format("{}: {} partial scans (queries) not indexed",
                                               (folder / manifest_file_name).string(),
                                               partial_scans));
  if (held_out > 0)
    scan.discovery.notes.push_back(
        fmt::format("{}: {} held-out shapes (sources of class queries) not indexed",
                    (folder / manifest_file_name).string(), held_out));
}

// The entry for the file of the nearest manifest.json above it that lists it, if any.
const ListedShape* listing_of(Scan& scan, const fs::path& file) {
  const fs::path target = fs::absolute(file).lexically_normal();
  for (fs::path folder = target.parent_path();; folder = folder.parent_path()) {
    auto known = scan.manifests.find(folder);
    if (known == scan.manifests.end()) {
      std::vector<ListedShape> listed;
      if (fs::is_regular_file(folder / manifest_file_name)) try {
          listed = read_listed_shapes(folder / manifest_file_name);
        } catch (const std::exception&) {  // a file named alone does not need its manifest
        }
      known = scan.manifests.emplace(folder, std::move(listed)).first;
    }
    for (const ListedShape& shape : known->second)
      if ((folder / shape.file).lexically_normal() == target) return &shape;
    if (folder == folder.root_path() || folder.empty()) return nullptr;
  }
}

// A file named on its own: with the name and label of a manifest above it that lists it.
void add_named_file(Scan& scan, const fs::path& path) {
  const ListedShape* listed = listing_of(scan, path);
  if (listed)
    add_file(scan, path, listed->name, listed->label);
  else
    add_file(scan, path, std::nullopt, std::nullopt);
}

void add_folder(Scan& scan, const fs::path& folder) {
  if (fs::is_regular_file(folder / manifest_file_name)) return add_manifest(scan, folder);
  std::vector<fs::path> files, folders;
  std::error_code error;
  for (const fs::directory_entry& item : fs::directory_iterator(folder, error)) {
    const std::string file_name = item.path().filename().string();
    if (file_name.starts_with('.')) continue;
    // Symbolic links to folders are not followed (no cycles); links to files are. A link
    // that leads nowhere (dangling, or a loop of links) is reported and skipped.
    std::error_code item_error;
    const bool link = item.is_symlink(item_error);
    const bool folder_item = !link && item.is_directory(item_error);
    const bool regular = item.is_regular_file(item_error);
    if (folder_item) {
      folders.push_back(item.path());
    } else if (has_mesh_extension(item.path())) {
      if (regular)
        files.push_back(item.path());
      else if (link && item_error)
        scan.discovery.errors.push_back(
            fmt::format("{}: cannot follow link ({})", item.path().string(), item_error.message()));
    }
  }
  if (error) {
    scan.discovery.errors.push_back(
        fmt::format("{}: cannot list folder ({})", folder.string(), error.message()));
    return;
  }
  std::sort(files.begin(), files.end());
  std::sort(folders.begin(), folders.end());
  for (const fs::path& file : files) add_file(scan, file, std::nullopt, std::nullopt);
  for (const fs::path& sub : folders) add_folder(scan, sub);
}

// Keeps the first entry of each file given more than once.
void drop_repeated_files(Discovery& discovery) {
  std::set<std::string> seen;
  int repeated = 0;
  std::erase_if(discovery.entries, [&](const IndexEntry& entry) {
    const bool again = !seen.insert(entry.absolute_path).second;
    repeated += again ? 1 : 0;
    return again;
  });
  if (repeated > 0)
    discovery.notes.push_back(
        fmt::format("{} file(s) given more than once, indexed once", repeated));
}

}  // namespace

bool resolves_inside(const fs::path& folder, const std::string& entry) {
  const fs::path written(entry);
  if (written.is_absolute()) return false;
  std::error_code error;
  const fs::path root = fs::weakly_canonical(fs::absolute(folder), error);
  if (error) return false;
  const fs::path resolved = fs::weakly_canonical(root / written, error);
  if (error) return false;
  // Inside: the folder's own parts are a prefix of the resolved path's.
  auto r = resolved.begin();
  for (auto f = root.begin(); f != root.end(); ++f, ++r)
    if (r == resolved.end() || *r != *f) return false;
  return r != resolved.end();
}

bool has_mesh_extension(const fs::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension == ".off" || extension == ".obj" || extension == ".ply" || extension == ".stl";
}

Discovery discover_mesh_files(std::span<const std::string> paths,
                              const std::optional<std::string>& label,
                              const DiscoveryRules& rules) {
  Discovery discovery;
  Scan scan{label, rules, discovery};
  for (const std::string& given : paths) {
    const fs::path path(given);
    std::error_code error;
    const fs::file_status status = fs::status(path, error);
    if (fs::is_directory(status))
      add_folder(scan, path);
    else if (fs::exists(status))
      add_named_file(scan, path);  // any extension: the loader judges
    else
      discovery.errors.push_back(fmt::format("{}: no such file or folder", given));
  }
  drop_repeated_files(discovery);
  for (std::string& note : make_names_unique(discovery.entries))
    discovery.notes.push_back(std::move(note));
  return discovery;
}

}  // namespace isopart
