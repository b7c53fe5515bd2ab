#include "bench_presets.hpp"

#include <stdexcept>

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
  p.collection.seed = 1;
  // Queries are cut from poses that are not stored: no stored shape is their source.
  p.collection.partials_from_unstored_poses = true;
  p.speed_probe_vertices = std::move(probes);
  return p;
}

}  // namespace

BenchPreset bench_preset(const std::string& name) {
  if (name == "small")
    return preset("small", "5 classes x 3 poses stored, 3 partial queries per class, ~2K vertices",
                  3, 3, 2000, {12500});
  if (name == "medium")
    return preset("medium", "5 classes x 4 poses stored, 6 partial queries per class, ~4K vertices",
                  4, 6, 4000, {12500});
  if (name == "large")
    return preset("large", "5 classes x 6 poses stored, 10 partial queries per class, ~8K vertices",
                  6, 10, 8000, {12500, 50000});
  throw std::invalid_argument("unknown benchmark preset \"" + name + "\" (small, medium or large)");
}

std::vector<std::string> bench_preset_names() {
  return {"small", "medium", "large"};
}

}  // namespace isopart::bench
