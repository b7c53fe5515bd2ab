// `isopart synth OUTDIR --from-folder DIR`: queries with ground truth cut from a folder
// of real meshes. Every mesh of DIR (or of its manifest) is a complete shape; per class,
// plane-cut crops and single-view range scans are cut from its stored models in turn
// (instance queries) and, as many again, from its held-out models (class queries: their
// source is not stored). A query's ground truth maps each of its vertices to the file
// vertex id of its source mesh; it holds for every model of its class that numbers the
// same vertices alike (as many points, at least half of the edges in common: TOSCA's and
// SCAPE's poses of one class), and the manifest lists those models (truth_targets). Layout of
// OUTDIR: manifest.json (completes point into DIR), partial/<class>_part<q>.off and .gt.txt,
// partial/<class>_scan<q>.off and .gt.txt, and with symmetric landmarks
// mirror/<name>.mirror.txt (line v = the file vertex mirroring file vertex v, -1 unknown).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "collection_reader.hpp"
#include "partial_recipe.hpp"
#include "range_scan.hpp"
#include "synth_collection.hpp"

namespace isopart::synth {

struct FolderQueryOptions {
  int partials = 0;     // plane-cut crops per class from stored models (and from held out)
  int range_scans = 0;  // single-view range scans per class, the same
  int hold_out = 0;     // models per class kept out of the store (kind "held_out")
  std::uint64_t seed = 1;
  // Shape name -> class; empty: the class is the name without trailing digits.
  std::map<std::string, std::string> classes;
  PartialOptions partial;
  RangeScanOptions range_scan;
  // Symmetric landmark pairs (file vertex ids) by shape name, or by a name prefix ending in
  // '*' (an exact name wins): each complete shape given pairs gets a mirror map
  // (landmark_mirror.hpp), so that benchmarks tell a flipped map from a wrong one. Pairs
  // with a file vertex the loaded mesh does not keep are left out.
  std::map<std::string, std::vector<std::pair<int, int>>> symmetry;
};

// A classes file: one "NAME CLASS" pair a line, blank lines and '#' comments ignored.
// Throws std::runtime_error "FILE:LINE: reason".
std::map<std::string, std::string> read_classes_file(const std::filesystem::path& file);

// A symmetry file: one "NAME A B" line per symmetric pair of landmark file vertices (A = B
// for a landmark on the symmetry plane); NAME a shape name or a prefix ending in '*'.
// Blank lines and '#' comments ignored. Throws std::runtime_error "FILE:LINE: reason".
std::map<std::string, std::vector<std::pair<int, int>>> read_symmetry_file(
    const std::filesystem::path& file);

// Loads every mesh of `folder` (in parallel), cuts the queries, and only then writes
// them and the manifest into `outdir`: a bad folder (no meshes, an unreadable mesh, a
// shape without a class, a class too small for the hold-out, a mesh too small to cut)
// throws std::runtime_error naming it, and nothing is written. Deterministic from the
// seed, whatever the thread count.
Manifest generate_folder_queries(const Collection& folder, const FolderQueryOptions& options,
                                 const std::filesystem::path& outdir,
                                 const Progress& progress = {});

}  // namespace isopart::synth
