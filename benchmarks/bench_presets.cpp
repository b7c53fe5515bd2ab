#include "bench_presets.hpp"

#include <stdexcept>

#include "creature_catalog.hpp"

namespace isopart::bench {

namespace {

BenchPreset preset(std::string name, std::string description, int poses, int partials, int vertices,
                   std::vector<int> probes) {
  BenchPreset p;
  p.name = std::move(name);
  p.description = std::move(description);
  p.collection.poses = poses;
  p.collection.partials = partials;
  p.collection.vertices = vertices;
  p.collection.classes = synth::original_creature_class_names();
  p.collection.seed = 1;
  // Queries are cut from poses that are not stored: no stored shape is their source.
  p.collection.partials_from_unstored_poses = true;
  p.speed_probe_vertices = std::move(probes);
  return p;
}

BenchPreset named_preset(const std::string& name) {
  if (name == "small")
    return preset("small", "5 classes x 3 poses stored, 3 partial queries per class, ~2K vertices",
                  3, 3, 2000, {12500});
  if (name == "medium")
    return preset("medium", "5 classes x 4 poses stored, 6 partial queries per class, ~4K vertices",
                  4, 6, 4000, {12500});
  if (name == "large")
    return preset("large", "5 classes x 6 poses stored, 10 partial queries per class, ~8K vertices",
                  6, 10, 8000, {12500, 50000});
  if (name == "real-like") {
    // Ten classes in two families of near duplicates (four humans and the gorilla; four
    // quadrupeds) and the centaur, queries from unstored poses, two single-view range scans
    // for every three plane cuts.
    BenchPreset p = preset("real-like",
                           "10 classes x 4 poses stored, 3 plane-cut partials and 2 range scans "
                           "per class, ~3.5K vertices; about 3 min on 2 cores",
                           4, 3, 3500, {12500});
    p.collection.classes = synth::creature_class_names();
    p.collection.range_scans = 2;
    // Wider poses: probe geodesics change by 3.3% on average between two poses (2.5% at
    // amplitude 1; synth_pose_isometry, 3.5K vertices).
    p.collection.pose_amplitude = 1.4;
    // Real bodies are front-back asymmetric: a nose, buttocks, a chest and calves (bulges
    // of about 6 cm on the 1.75 m human); without them the half turn is as isometric as
    // the truth (docs/experiments/2026-12-24-half-turn-as-isometric-as-truth.md).
    p.collection.front_back_features = 3;
    p.collection.range_scan.remesh_probability = 1;  // a scan never has the stored connectivity
    p.collection.range_scan.depth_noise = 0.003;
    p.collection.range_scan.min_elevation_degrees = -15;  // a camera on a tripod
    p.collection.range_scan.max_elevation_degrees = 50;
    return p;
  }
  throw std::invalid_argument("unknown benchmark preset \"" + name +
                              "\" (small, medium, large or real-like)");
}
}  // namespace

BenchPreset bench_preset(const std::string& name, unsigned seed) {
  BenchPreset p = named_preset(name);
  if (seed != 0) p.collection.seed = seed;
  return p;
}

std::vector<std::string> bench_preset_names() {
  return {"small", "medium", "large", "real-like"};
}

}  // namespace isopart::bench
