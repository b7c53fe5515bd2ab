// Reading a shape collection: a folder with a manifest.json (as `isopart synth` writes),
// or a folder of OFF files laid out like TOSCA or SCAPE, where the class is the file
// name without its trailing digits and shapes of one class share vertex ids (so they
// need no ground-truth files). Both give the same manifest structure.
#pragma once

#include <filesystem>
#include <string>

#include "collection_manifest.hpp"

namespace isopart::synth {

struct Collection {
  std::filesystem::path root;  // manifest paths are relative to it
  Manifest manifest;

  std::filesystem::path path_of(const std::string& relative) const { return root / relative; }
};

// "cat10" -> "cat", "mesh_003" -> "mesh", "david" -> "david".
std::string label_of_stem(const std::string& stem);

// Vertex count from an OFF header; 0 when the file is not OFF.
int off_vertex_count(const std::filesystem::path& file);

// Every *.off of the folder (not recursive) as a complete shape: label from the stem,
// pose = its trailing number (0 if none), scale 1, no mirror map. Ordered by label, then
// pose. Classes whose members differ in vertex count are listed in
// parameters["warnings"], since their vertex ids cannot be ground truth.
Manifest manifest_of_folder(const std::filesystem::path& folder);

// folder/manifest.json when it exists, else manifest_of_folder(folder). Throws
// std::runtime_error when the folder holds neither.
Collection read_collection(const std::filesystem::path& folder);

// The same manifest with its paths made relative to another folder.
Manifest rebased(const Manifest& manifest, const std::filesystem::path& from,
                 const std::filesystem::path& to);

}  // namespace isopart::synth
