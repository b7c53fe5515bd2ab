// search_benchmark: the combinatorial search and the ranking scan, bounded against
// exhaustive, measured in one run. Usage: search_benchmark MESH [MESH...]
// Each mesh is matched against a rescaled copy of itself and against the others (M=5 of
// N=10); then ranking scans over 100, 1000 and 10000 stored shapes (perturbed copies of
// the given shapes' extremity blocks) time the bounded and the exhaustive scan.
#include <fmt/core.h>

#include <chrono>
#include <random>

#include "mesh_io.hpp"
#include "ranking.hpp"

namespace {

using namespace isopart;

double seconds_of(const auto& work) {
  const auto start = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: search_benchmark MESH [MESH...]\n");
    return 2;
  }
  std::vector<ShapeDescriptor> shapes;
  for (int a = 1; a < argc; ++a) shapes.push_back(describe_shape(load_mesh(argv[a]).mesh, {}));

  fmt::print("combinatorial search, M=5 into N=10, K=5 (30240 maps per pair)\n");
  double brute_total = 0, bound_total = 0;
  long long brute_maps = 0, bound_maps = 0;
  int identical = 0, pairs = 0;
  for (const auto& source : shapes)
    for (const auto& target : shapes) {
      SearchProblem problem;
      problem.source_geodesics = 0.37 * source.samples.geodesics.topLeftCorner(5, 5);
      problem.target_geodesics = target.samples.geodesics.topLeftCorner(10, 10);
      std::vector<SparseMap> brute, bound;
      SearchStats brute_stats, bound_stats;
      constexpr int repeats = 20;
      brute_total += seconds_of([&] {
                       for (int r = 0; r < repeats; ++r)
                         brute = k_best_maps_brute_force(problem, &brute_stats);
                     }) /
                     repeats;
      bound_total += seconds_of([&] {
                       for (int r = 0; r < repeats; ++r)
                         bound = k_best_maps_branch_and_bound(problem, &bound_stats);
                     }) /
                     repeats;
      brute_maps += brute_stats.complete_maps_scored / repeats;
      bound_maps += bound_stats.complete_maps_scored / repeats;
      bool same = brute.size() == bound.size();
      for (std::size_t i = 0; same && i < brute.size(); ++i)
        same =
            brute[i].target_of == bound[i].target_of && brute[i].distortion == bound[i].distortion;
      identical += same;
      ++pairs;
    }
  fmt::print(
      "  {} pairs: brute force {:.3f} ms/pair, branch and bound {:.3f} ms/pair, "
      "speed-up {:.1f}x; maps scored {} vs {}; identical K best: {}/{}\n",
      pairs, 1e3 * brute_total / pairs, 1e3 * bound_total / pairs, brute_total / bound_total,
      brute_maps / pairs, bound_maps / pairs, identical, pairs);

  fmt::print("ranking scan (top 10), query = first shape at scale 0.37\n");
  const Eigen::MatrixXd query = 0.37 * shapes[0].samples.geodesics.topLeftCorner(5, 5);
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0, 0.03);
  for (int count : {100, 1000, 10000}) {
    std::vector<ExtremityBlock> blocks(count);
    for (int b = 0; b < count; ++b) {
      const ShapeDescriptor& base = shapes[b % shapes.size()];
      Eigen::MatrixXd g = base.samples.geodesics.topLeftCorner(10, 10);
      for (int i = 0; i < 10; ++i)  // a distinct near-isometric variant of a real shape
        for (int j = i + 1; j < 10; ++j) g(i, j) = g(j, i) = g(i, j) * (1 + noise(rng));
      blocks[b].name = fmt::format("shape{:05d}", b);
      blocks[b].geodesics = g;
    }
    for (int threads : {1, 2}) {
      RankingParams params;
      params.threads = threads;
      std::vector<RankedShape> fast, slow;
      RankingStats fast_stats;
      const double t_fast =
          seconds_of([&] { fast = rank_shapes(query, blocks, params, &fast_stats); });
      params.exhaustive = true;
      const double t_slow = seconds_of([&] { slow = rank_shapes(query, blocks, params); });
      bool same = fast.size() == slow.size();
      for (std::size_t r = 0; same && r < fast.size(); ++r)
        same = fast[r].block == slow[r].block && fast[r].best.distortion == slow[r].best.distortion;
      fmt::print(
          "  {:5d} shapes, {} thread(s): bounded {:.3f} s ({:.0f} shapes/s/core, {} "
          "abandoned), exhaustive {:.3f} s ({:.0f} shapes/s/core), speed-up {:.1f}x, "
          "same ranking: {}\n",
          count, threads, t_fast, count / t_fast / threads, fast_stats.shapes_abandoned, t_slow,
          count / t_slow / threads, t_slow / t_fast, same ? "yes" : "NO");
    }
  }
  return 0;
}
