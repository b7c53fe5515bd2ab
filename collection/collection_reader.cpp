// Folder scan with TOSCA/SCAPE naming, and manifest loading.
#include "collection_reader.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

namespace isopart::synth {

namespace {

std::string lowercase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

int trailing_number(const std::string& stem) {
  std::size_t start = stem.size();
  while (start > 0 && std::isdigit(static_cast<unsigned char>(stem[start - 1]))) --start;
  if (start == stem.size()) return 0;
  const std::string digits = stem.substr(start, 9);  // keeps it within int
  return std::stoi(digits);
}

}  // namespace

std::string label_of_stem(const std::string& stem) {
  std::size_t end = stem.size();
  while (end > 0 && std::isdigit(static_cast<unsigned char>(stem[end - 1]))) --end;
  while (end > 0 && (stem[end - 1] == '_' || stem[end - 1] == '-' || stem[end - 1] == '.')) --end;
  return end == 0 ? stem : stem.substr(0, end);
}

int off_vertex_count(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string token;
  auto next_token = [&]() {
    while (in >> token) {
      if (token[0] != '#') return true;
      std::string rest;
      std::getline(in, rest);
    }
    return false;
  };
  if (!next_token() || !token.ends_with("OFF")) return 0;  // OFF, COFF, NOFF, STOFF, ...
  if (!next_token()) return 0;
  try {
    return std::stoi(token);
  } catch (const std::exception&) {
    return 0;
  }
}

Manifest manifest_of_folder(const std::filesystem::path& folder) {
  Manifest manifest;
  manifest.generator = "isopart folder reader";
  std::vector<std::tuple<std::string, int, std::string>> files;  // label, pose, file name
  for (const auto& item : std::filesystem::directory_iterator(folder)) {
    if (!item.is_regular_file() || lowercase(item.path().extension().string()) != ".off") continue;
    const std::string stem = item.path().stem().string();
    files.emplace_back(label_of_stem(stem), trailing_number(stem), item.path().filename().string());
  }
  std::sort(files.begin(), files.end());
  std::map<std::string, std::set<int>> counts_of_label;
  for (const auto& [label, pose, file] : files) {
    ManifestEntry entry;
    entry.file = file;
    entry.name = std::filesystem::path(file).stem().string();
    entry.label = label;
    entry.kind = "complete";
    entry.pose = pose;
    entry.vertex_count = off_vertex_count(folder / file);
    counts_of_label[label].insert(entry.vertex_count);
    manifest.shapes.push_back(std::move(entry));
  }
  nlohmann::json warnings = nlohmann::json::array();
  for (const auto& [label, counts] : counts_of_label)
    if (counts.size() > 1)
      warnings.push_back("class '" + label +
                         "': shapes differ in vertex count, vertex ids are no ground truth");
  manifest.parameters = {{"folder", folder.string()}, {"warnings", warnings}};
  return manifest;
}

Collection read_collection(const std::filesystem::path& folder) {
  if (!std::filesystem::is_directory(folder))
    throw std::runtime_error(folder.string() + ": not a folder");
  const std::filesystem::path manifest_file = folder / "manifest.json";
  if (std::filesystem::exists(manifest_file)) return {folder, read_manifest(manifest_file)};
  Manifest manifest = manifest_of_folder(folder);
  if (manifest.shapes.empty())
    throw std::runtime_error(folder.string() + ": no manifest.json and no .off files");
  return {folder, std::move(manifest)};
}

Manifest rebased(const Manifest& manifest, const std::filesystem::path& from,
                 const std::filesystem::path& to) {
  const std::filesystem::path target = std::filesystem::weakly_canonical(to);
  auto rebase = [&](std::string& relative) {
    if (relative.empty()) return;
    relative =
        std::filesystem::weakly_canonical(from / relative).lexically_relative(target).string();
  };
  Manifest result = manifest;
  for (auto& entry : result.shapes) {
    rebase(entry.file);
    rebase(entry.mirror);
    rebase(entry.ground_truth);
  }
  return result;
}

}  // namespace isopart::synth
