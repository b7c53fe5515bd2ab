// synth_pose_isometry: how far posing a synthetic class changes its geodesic distances.
// For each class, geodesics between probe vertices (extremity tips plus random vertices)
// on the rest mesh and on poses 0..P-1 (as `isopart synth` makes them); reports the
// relative change |g_pose / g_rest - 1| and between every two poses.
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <vector>

#include "class_model.hpp"
#include "creature_catalog.hpp"
#include "deterministic_random.hpp"
#include "geodesics.hpp"
#include "partial_recipe.hpp"
#include "synth_collection.hpp"

namespace {

using namespace isopart;
using namespace isopart::synth;

struct Options {
  SynthOptions synth;
  int random_probes = 10;
  std::string backend = "heat";
  double amplitude = 1;
};

// distances[p][q] between probes p and q on one mesh.
std::vector<std::vector<double>> probe_distances(const Mesh& mesh, const std::vector<int>& probes,
                                                 GeodesicBackend backend) {
  const auto solver = make_geodesic_solver(mesh, backend);
  std::vector<std::vector<double>> distances;
  for (const int p : probes) {
    const std::vector<double> field = solver->distances_from(p);
    std::vector<double> row;
    for (const int q : probes) row.push_back(field[q]);
    distances.push_back(std::move(row));
  }
  return distances;
}

struct Change {
  double max = 0, sum = 0;
  int count = 0;
  std::pair<int, int> worst_pair{-1, -1};
  std::vector<double> all;
  void add(double relative, int p, int q) {
    if (relative > max) {
      max = relative;
      worst_pair = {p, q};
    }
    sum += relative;
    ++count;
    all.push_back(relative);
  }
  double mean() const { return count ? sum / count : 0; }
  double percentile(double p) {
    if (all.empty()) return 0;
    std::sort(all.begin(), all.end());
    return all[static_cast<std::size_t>(p * (all.size() - 1))];
  }
};

// Relative change of every probe pair farther apart than a tenth of the largest one.
void compare(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b,
             Change& change) {
  double largest = 0;
  for (const auto& row : a) largest = std::max(largest, *std::max_element(row.begin(), row.end()));
  for (std::size_t p = 0; p < a.size(); ++p)
    for (std::size_t q = p + 1; q < a.size(); ++q)
      if (a[p][q] > 0.1 * largest)
        change.add(std::abs(b[p][q] / a[p][q] - 1), static_cast<int>(p), static_cast<int>(q));
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  CLI::App app{"Geodesic preservation between the poses of the synthetic classes"};
  app.add_option("--classes", options.synth.classes, "Classes (default all)")->delimiter(',');
  app.add_option("--poses", options.synth.poses, "Poses per class")->capture_default_str();
  app.add_option("--seed", options.synth.seed, "Collection seed")->capture_default_str();
  app.add_option("--vertices", options.synth.vertices, "Vertices per shape")->capture_default_str();
  app.add_option("--random-probes", options.random_probes, "Random probe vertices besides the tips")
      ->capture_default_str();
  app.add_option("--geodesics", options.backend, "heat or dijkstra")->capture_default_str();
  app.add_option("--amplitude", options.amplitude, "Scale of every joint range")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  const GeodesicBackend backend = parse_geodesic_backend(options.backend);
  const std::vector<std::string> classes =
      options.synth.classes.empty() ? creature_class_names() : options.synth.classes;

  fmt::print("geodesics {}, {} poses per class, seed {}, ~{} vertices, amplitude {}\n",
             options.backend, options.synth.poses, options.synth.seed, options.synth.vertices,
             options.amplitude);
  fmt::print("{:<8} {:>6} {:>6} | {:>9} {:>9} {:>9} | {:>9} {:>9} | {}\n", "class", "probes",
             "pairs", "rest:mean", "rest:p95", "rest:max", "pose:mean", "pose:max",
             "worst pair (rest vs pose)");
  Change overall_rest, overall_pose;
  for (const auto& name : classes) {
    const ClassModel model = build_class_model(creature_class(name), meshing_params(options.synth));
    std::vector<int> probes;
    std::vector<std::string> probe_names;
    for (int e = 0; e < static_cast<int>(model.creature.extremities.size()); ++e) {
      probes.push_back(extremity_tip_vertex(model, e));
      probe_names.push_back(model.creature.extremities[e].name);
    }
    DeterministicRandom random(derive_seed(options.synth.seed, name + "/probes"));
    for (int r = 0; r < options.random_probes; ++r) {
      probes.push_back(random.below(model.rest.vertex_count()));
      probe_names.push_back("vertex " + std::to_string(probes.back()));
    }

    const auto rest = probe_distances(model.rest, probes, backend);
    std::vector<std::vector<std::vector<double>>> poses;
    Change to_rest, between;
    for (int k = 0; k < options.synth.poses; ++k) {
      const Mesh posed = class_pose(model, options.synth.seed, k, options.amplitude).mesh;
      poses.push_back(probe_distances(posed, probes, backend));
      compare(rest, poses.back(), to_rest);
      compare(rest, poses.back(), overall_rest);
    }
    for (std::size_t i = 0; i < poses.size(); ++i)
      for (std::size_t j = i + 1; j < poses.size(); ++j) {
        compare(poses[i], poses[j], between);
        compare(poses[i], poses[j], overall_pose);
      }
    const auto [p, q] = to_rest.worst_pair;
    fmt::print("{:<8} {:>6} {:>6} | {:>9.4f} {:>9.4f} {:>9.4f} | {:>9.4f} {:>9.4f} | {} - {}\n",
               name, probes.size(), to_rest.count / std::max(1, options.synth.poses),
               to_rest.mean(), to_rest.percentile(0.95), to_rest.max, between.mean(), between.max,
               p < 0 ? "" : probe_names[p], q < 0 ? "" : probe_names[q]);
  }
  fmt::print("{:<8} {:>6} {:>6} | {:>9.4f} {:>9.4f} {:>9.4f} | {:>9.4f} {:>9.4f}\n", "all", "", "",
             overall_rest.mean(), overall_rest.percentile(0.95), overall_rest.max,
             overall_pose.mean(), overall_pose.max);
  return 0;
}
