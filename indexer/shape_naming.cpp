// Making shape names unique within a batch (rule in shape_naming.hpp).
#include "shape_naming.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <set>

namespace isopart {
namespace {

// The last `depth` folder names above the file, joined with '/', then the name.
std::string name_with_folders(const IndexEntry& entry, const std::string& name, int depth) {
  std::vector<std::string> folders;
  for (const auto& part : std::filesystem::path(entry.absolute_path).parent_path())
    if (part != "/" && !part.empty()) folders.push_back(part.string());
  std::string result = name;
  for (int k = 0; k < depth && k < static_cast<int>(folders.size()); ++k)
    result = folders[folders.size() - 1 - k] + "/" + result;
  return result;
}

int folder_depth(const IndexEntry& entry) {
  int depth = 0;
  for (const auto& part : std::filesystem::path(entry.absolute_path).parent_path())
    depth += (part != "/" && !part.empty()) ? 1 : 0;
  return depth;
}

}  // namespace

std::vector<std::string> make_names_unique(std::vector<IndexEntry>& entries) {
  std::vector<std::string> notes;
  std::map<std::string, std::vector<std::size_t>> by_name;
  for (std::size_t i = 0; i < entries.size(); ++i) by_name[entries[i].name].push_back(i);

  for (const auto& [name, members] : by_name) {
    if (members.size() < 2) continue;
    int max_depth = 0;
    for (std::size_t i : members) max_depth = std::max(max_depth, folder_depth(entries[i]));
    std::vector<std::string> renamed;
    for (int depth = 1; depth <= max_depth; ++depth) {
      renamed.clear();
      for (std::size_t i : members) renamed.push_back(name_with_folders(entries[i], name, depth));
      if (std::set<std::string>(renamed.begin(), renamed.end()).size() == renamed.size()) break;
    }
    std::string list;
    for (std::size_t k = 0; k < members.size(); ++k) {
      entries[members[k]].name = renamed.empty() ? name : renamed[k];
      list += fmt::format("{}'{}'", k ? ", " : "", entries[members[k]].name);
    }
    notes.push_back(
        fmt::format("{} files are named '{}': stored as {}", members.size(), name, list));
  }

  // Anything still equal (a renamed file meeting another's name): numbered, in order.
  std::set<std::string> used;
  for (IndexEntry& entry : entries) {
    if (used.insert(entry.name).second) continue;
    const std::string base = entry.name;
    for (int k = 2; !used.insert(entry.name).second; ++k)
      entry.name = fmt::format("{}~{}", base, k);
    notes.push_back(
        fmt::format("{}: name '{}' taken, stored as '{}'", entry.path, base, entry.name));
  }
  return notes;
}

}  // namespace isopart
