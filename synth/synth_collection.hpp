// `isopart synth`: a deterministic collection of posed creature classes and partial
// scans with ground truth, written as OFF meshes, text maps and a manifest.
//
// Layout of OUTDIR:
//   complete/<class><k>.off         pose k of a class (k = 0 .. poses-1); all poses of a
//                                   class share connectivity, so vertex ids are ground truth
//   mirror/<class>.mirror.txt       line v = mirror vertex of v (x -> -x), exact
//   partial/<class>_part<q>.off     partial scan q of a class, scaled, vertex order shuffled
//   partial/<class>_part<q>.gt.txt  line i = vertex id (class connectivity) of vertex i
//   partial/<class>_scan<q>.off     single-view range scan q (manifest: "scan":
//   partial/<class>_scan<q>.gt.txt  "range_scan"; plane cuts say "plane_cut")
//   manifest.json                   see engine/collection_manifest.hpp
// Partials are cut from stored poses (partial q from pose q mod poses) or, with
// partials_from_unstored_poses, from poses numbered poses + q (range scans: poses +
// partials + q) that are never written:
// then no stored shape is the partial's source, yet its ground truth holds for every
// stored pose of the class (manifest: "source_stored": false).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "class_model.hpp"
#include "collection_manifest.hpp"
#include "partial_recipe.hpp"
#include "range_scan.hpp"
#include "symmetric_surface.hpp"

namespace isopart::synth {

struct SynthOptions {
  std::vector<std::string> classes;  // empty: all built-in classes
  int poses = 6;                     // complete shapes per class
  int partials = 6;                  // plane-cut partial scans per class
  int range_scans = 0;               // single-view range scans per class
  std::uint64_t seed = 1;
  int vertices = 5000;  // of each complete shape, roughly
  bool partials_from_unstored_poses = false;
  double pose_amplitude = 1;       // scale of every joint range of the poses
  double front_back_features = 0;  // bipeds' front-back features (creature_class)
  PartialOptions partial;
  RangeScanOptions range_scan;
};

using Progress = std::function<void(const std::string&)>;

SymmetricMeshingParams meshing_params(const SynthOptions& options);

// The pose a partial (a range scan) is cut from.
int source_pose_of_partial(const SynthOptions& options, int partial);
int source_pose_of_range_scan(const SynthOptions& options, int scan);

std::string complete_name(const std::string& class_name, int pose);
std::string partial_name(const std::string& class_name, int partial);
std::string range_scan_name(const std::string& class_name, int scan);

// Writes the collection into `outdir` (created if needed; files of the same names are
// replaced) and returns its manifest. Classes are built in parallel; the output does not
// depend on the thread count. Throws std::invalid_argument for bad options.
Manifest generate_collection(const SynthOptions& options, const std::filesystem::path& outdir,
                             const Progress& progress = {});

}  // namespace isopart::synth
