// The named benchmark presets of `isopart bench`: which synthetic collection is made
// (when no collection is given) and at which mesh sizes the speed probes run.
#pragma once

#include <string>
#include <vector>

#include "synth_collection.hpp"

namespace isopart::bench {

struct BenchPreset {
  std::string name;
  std::string description;
  synth::SynthOptions collection;
  std::vector<int> speed_probe_vertices;  // one synthetic human meshed at each size
};

// "small" (the default, about 15 s on 2 cores: CI's smoke test), "medium", "large" (the
// five original classes), "real-like" (all ten classes, range scans too), its collection
// drawn with `seed` (0: the preset's own, 1). Throws std::invalid_argument for another
// name.
BenchPreset bench_preset(const std::string& name, unsigned seed = 0);
std::vector<std::string> bench_preset_names();

}  // namespace isopart::bench
