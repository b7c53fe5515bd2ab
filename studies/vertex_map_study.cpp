// vertex_map_study: the chosen dense map extended to every vertex, by each method, against
// ground truth. Every partial of a collection (and its complete pairs with --complete) is
// matched as `isopart match` matches a pair (pair_matching.hpp); its map is extended by the
// nearest matched sample and by geodesic trilateration at several K, with and without the
// second sweep; one line per pair (D_grd of the dense map, then per method the mean
// per-vertex error x 100 / sqrt(area) and the fraction within 0.1), then the means over all
// pairs and over the pairs whose dense map is right (D_grd <= 0.1).
//
//   vertex_map_study DIR [--max-pairs N] [--complete]
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <vector>

#include "collection_reader.hpp"
#include "correspondence_evaluation.hpp"
#include "evaluation.hpp"
#include "mesh_io.hpp"
#include "pair_matching.hpp"
#include "stopwatch.hpp"
#include "summary_statistics.hpp"
#include "vertex_map.hpp"

namespace {

using namespace isopart;
using synth::Collection;
using synth::read_collection;

struct Variant {
  std::string name;
  VertexMapParams params;
};

std::vector<Variant> variants() {
  std::vector<Variant> list;
  VertexMapParams nearest;
  nearest.method = VertexMapMethod::nearest_sample;
  list.push_back({"nearest", nearest});
  const auto add = [&](int k, int rounds, double field, double landmark) {
    VertexMapParams p;
    p.nearest_samples = k;
    p.landmark_rounds = rounds;
    p.field_factor = field;
    p.landmark_factor = landmark;
    list.push_back({fmt::format("K{} L{} f{} l{}", k, rounds, field, landmark), p});
  };
  add(10, 0, 3, 4);
  VertexMapParams exhaustive;
  exhaustive.exhaustive = true;
  list.push_back({"exhaustive", exhaustive});
  list.push_back({"kept", VertexMapParams{}});
  return list;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Per-vertex maps by each method against ground truth"};
  std::string folder;
  int max_pairs = -1;
  bool complete = false;
  app.add_option("DIR", folder, "collection with ground truth (isopart synth output)")->required();
  app.add_option("--max-pairs", max_pairs, "at most this many partial pairs");
  app.add_flag("--complete", complete, "complete pairs too");
  CLI11_PARSE(app, argc, argv);

  const Collection collection = read_collection(folder);
  bench::PairPlanOptions plan;
  plan.max_partials = max_pairs;
  plan.max_complete_pairs = complete ? max_pairs : 0;
  const std::vector<Variant> methods = variants();
  std::vector<std::vector<double>> error(methods.size()), within(methods.size());
  std::vector<std::vector<double>> right_error(methods.size()), right_within(methods.size());
  std::vector<double> seconds(methods.size(), 0);
  fmt::print("{:<28} {:>6}", "pair", "D_grd");
  for (const Variant& m : methods) fmt::print(" | {:>15}", m.name);
  fmt::print("\n");
  for (const bench::CorrespondencePair& p :
       bench::plan_correspondence_pairs(collection.manifest, plan)) {
    const LoadedMesh source = load_mesh(collection.path_of(p.source->file).string());
    const LoadedMesh target = load_mesh(collection.path_of(p.target->file).string());
    const bench::PairTruth truth =
        bench::pair_truth(collection, p, source.mesh.vertex_count(), target.mesh.vertex_count());
    if (truth.truth.empty()) continue;
    const PairMatch pair =
        match_meshes(source.mesh, p.source->name, target.mesh, p.target->name, {});
    const auto solver = make_geodesic_solver(target.mesh, GeodesicBackend::heat);
    const double d_grd = ground_truth_distortion(
        to_file_vertices(pair.result.dense().pairs, pair.source_shape, pair.target_shape),
        truth.truth, target.mesh, *solver, pair.target_shape.samples.max_geodesic);
    fmt::print("{:<28} {:>6.3f}", p.source->name + ">" + p.target->name, d_grd);
    for (std::size_t m = 0; m < methods.size(); ++m) {
      const auto start = std::chrono::steady_clock::now();
      const std::vector<int> image =
          vertex_map(source.mesh, pair.source_shape, target.mesh, pair.target_shape,
                     pair.result.dense().pairs, pair.result.kappa(), methods[m].params);
      seconds[m] += seconds_since(start);
      const VertexMapScore s = vertex_map_score(vertex_map_errors(
          file_vertex_map(image, source.mesh, vertex_map_length(source), target.mesh), truth.truth,
          target.mesh));
      fmt::print(" | {:>7.2f} {:>6.3f}", s.mean_error_x100, s.within_01);
      error[m].push_back(s.mean_error_x100);
      within[m].push_back(s.within_01);
      if (d_grd <= bench::right_map_d_grd) {
        right_error[m].push_back(s.mean_error_x100);
        right_within[m].push_back(s.within_01);
      }
    }
    fmt::print("\n");
    std::fflush(stdout);
  }
  const auto summary = [&](const char* title, const std::vector<std::vector<double>>& e,
                           const std::vector<std::vector<double>>& w) {
    fmt::print("{:<28} {:>6}", title, e[0].size());
    for (std::size_t m = 0; m < methods.size(); ++m)
      fmt::print(" | {:>7.2f} {:>6.3f}", bench::mean_of(e[m]), bench::mean_of(w[m]));
    fmt::print("\n");
  };
  summary("mean, all pairs", error, within);
  summary("mean, right dense maps", right_error, right_within);
  fmt::print("{:<35}", "seconds per pair");
  for (std::size_t m = 0; m < methods.size(); ++m)
    fmt::print(" | {:>15.3f}", seconds[m] / std::max<std::size_t>(1, error[m].size()));
  fmt::print("\n");
  return 0;
}
