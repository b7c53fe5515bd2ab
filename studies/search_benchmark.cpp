// search_benchmark: the combinatorial search and the ranking scan, bounded against
// exhaustive, measured in one run. Usage: search_benchmark MESH [MESH...]
// Each mesh is matched against a rescaled copy of itself and against the others (M=5 of
// N=10); then ranking scans at the default parameters (M=5 into N=16, top 10) over 100,
// 1000 and 10000 stored shapes (perturbed copies of the given shapes' extremity blocks)
// time the bounded scan in shapes/s/core, and check it against the exhaustive scan on
// 100 shapes, one thread.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <string>

#include "mesh_io.hpp"
#include "ranking.hpp"

namespace {

using namespace isopart;

constexpr int ranking_repeats = 5;
constexpr int exhaustive_limit = 100;  // shapes: the exhaustive check is slow at N=16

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

  for (const auto& shape : shapes)
    if (shape.samples.size() < RankingParams{}.extremities) {
      fmt::print(stderr, "search_benchmark: every mesh needs at least {} samples\n",
                 RankingParams{}.extremities);
      return 2;
    }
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
      identical += brute == bound;
      ++pairs;
    }
  fmt::print(
      "  {} pairs: brute force {:.3f} ms/pair, branch and bound {:.3f} ms/pair, "
      "speed-up {:.1f}x; maps scored {} vs {}; identical K best: {}/{}\n",
      pairs, 1e3 * brute_total / pairs, 1e3 * bound_total / pairs, brute_total / bound_total,
      brute_maps / pairs, bound_maps / pairs, identical, pairs);

  const RankingParams defaults;
  fmt::print(
      "ranking scan at the defaults (M=5 into N={}, top {}), query = first shape at scale "
      "0.37; median of {} timings\n",
      defaults.extremities, defaults.top, ranking_repeats);
  const int n = defaults.extremities;
  const Eigen::MatrixXd query = 0.37 * shapes[0].samples.geodesics.topLeftCorner(5, 5);
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0, 0.03);
  for (int count : {100, 1000, 10000}) {
    std::vector<ExtremityBlock> blocks(count);
    for (int b = 0; b < count; ++b) {
      const ShapeDescriptor& base = shapes[b % shapes.size()];
      Eigen::MatrixXd g = base.samples.geodesics.topLeftCorner(n, n);
      for (int i = 0; i < n; ++i)  // a distinct near-isometric variant of a real shape
        for (int j = i + 1; j < n; ++j) g(i, j) = g(j, i) = g(i, j) * (1 + noise(rng));
      blocks[b].name = fmt::format("shape{:05d}", b);
      blocks[b].geodesics = g;
    }
    for (int threads : {1, 2}) {
      RankingParams params;
      params.threads = threads;
      std::vector<RankedShape> fast;
      RankingStats fast_stats;
      std::vector<double> timings;
      for (int r = 0; r < ranking_repeats; ++r)
        timings.push_back(
            seconds_of([&] { fast = rank_shapes(query, blocks, params, &fast_stats); }));
      std::sort(timings.begin(), timings.end());
      const double t_fast = timings[timings.size() / 2];
      std::string check = "exhaustive not run (524160 maps per shape at N=16)";
      if (count <= exhaustive_limit && threads == 1) {
        params.exhaustive = true;
        std::vector<RankedShape> slow;
        const double t_slow = seconds_of([&] { slow = rank_shapes(query, blocks, params); });
        bool same = fast.size() == slow.size();
        for (std::size_t r = 0; same && r < fast.size(); ++r)
          same = fast[r].block == slow[r].block && fast[r].best == slow[r].best;
        check = fmt::format("exhaustive {:.3f} s ({:.0f} shapes/s/core), same ranking: {}", t_slow,
                            count / t_slow / threads, same ? "yes" : "NO");
      }
      fmt::print(
          "  {:5d} shapes, {} thread(s): bounded {:.4f} s = {:.0f} shapes/s/core, {:.1f} us a "
          "shape per core ({} abandoned); {}\n",
          count, threads, t_fast, count / t_fast / threads, 1e6 * t_fast * threads / count,
          fast_stats.shapes_abandoned, check);
    }
  }
  return 0;
}
