// The branch-and-bound search returns exactly the brute force's K best maps.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "combinatorial_search.hpp"
#include "test_random_metric.hpp"

using namespace isopart;

namespace {

enum class Kind { generic, ties, near_degenerate };

Eigen::MatrixXd random_symmetric(int n, Kind kind, std::mt19937& rng) {
  std::uniform_real_distribution<double> uniform(0.1, 1.0);
  std::uniform_int_distribution<int> small_integer(1, 3);
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      double value = uniform(rng);
      if (kind == Kind::ties) value = small_integer(rng);  // many equal scores
      if (kind == Kind::near_degenerate && (i + j) % 3 == 0) value = 1e-9 * uniform(rng);
      d(i, j) = d(j, i) = value;
    }
  return d;
}

void require_same(const std::vector<SparseMap>& expected, const std::vector<SparseMap>& actual) {
  REQUIRE(expected.size() == actual.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    CHECK(expected[i].target_of == actual[i].target_of);
    CHECK(expected[i].distortion == actual[i].distortion);  // bit-identical
  }
}

}  // namespace

TEST_CASE("branch and bound equals brute force on random instances", "[search]") {
  std::mt19937 rng(2024);
  long long brute_scored = 0, bound_scored = 0;
  for (DistortionMeasure measure :
       {DistortionMeasure::scale_invariant, DistortionMeasure::normalized_geodesic})
    for (Kind kind : {Kind::generic, Kind::ties, Kind::near_degenerate})
      for (int trial = 0; trial < 12; ++trial) {
        SearchProblem problem;
        const int m = 3 + trial % 3, n = m + trial % 4;
        problem.source_geodesics = random_symmetric(m, kind, rng);
        problem.target_geodesics = random_symmetric(n, kind, rng);
        problem.measure = measure;
        problem.k = 1 + trial % 7;
        INFO("measure " << to_string(measure) << " kind " << int(kind) << " trial " << trial);
        SearchStats brute, bound;
        const auto expected = k_best_maps_brute_force(problem, &brute);
        const auto actual = k_best_maps_branch_and_bound(problem, &bound);
        require_same(expected, actual);
        brute_scored += brute.complete_maps_scored;
        bound_scored += bound.complete_maps_scored;
      }
  CHECK(bound_scored < brute_scored);  // the bound prunes something
}

TEST_CASE("branch and bound equals brute force at the paper's size, M=5 of N=10", "[search]") {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 4; ++trial) {
    SearchProblem problem;
    problem.source_geodesics = random_symmetric(5, Kind::generic, rng);
    problem.target_geodesics = random_symmetric(10, trial % 2 ? Kind::ties : Kind::generic, rng);
    problem.k = 5;
    SearchStats brute;
    const auto expected = k_best_maps_brute_force(problem, &brute);
    CHECK(brute.complete_maps_scored == 30240);  // M! C(N, M)
    require_same(expected, k_best_maps_branch_and_bound(problem));
  }
}

TEST_CASE("a planted isometry is found first, and the worst-wanted bound filters", "[search]") {
  std::mt19937 rng(11);
  const Eigen::MatrixXd target = random_symmetric(10, Kind::generic, rng);
  const std::vector<int> planted{7, 2, 9, 4, 0};
  Eigen::MatrixXd source(5, 5);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) source(i, j) = 0.5 * target(planted[i], planted[j]);
  SearchProblem problem{source, target, DistortionMeasure::scale_invariant, 5};
  const auto best = k_best_maps_branch_and_bound(problem);
  REQUIRE(best.size() == 5);
  CHECK(best[0].target_of == planted);
  CHECK(best[0].distortion == Approx(0).margin(1e-12));

  problem.worst_wanted = best[2].distortion;
  const auto bounded = k_best_maps_branch_and_bound(problem);
  require_same(k_best_maps_brute_force(problem), bounded);
  CHECK(bounded.size() <= 3);
  for (const auto& map : bounded) CHECK(map.distortion <= best[2].distortion);
}

TEST_CASE("branch and bound equals brute force at the ranking scan's and the matcher's sizes",
          "[search]") {
  // M=5 into N=16 as the scan (K=1 under a bound shared across shapes) and the matcher
  // (K=40) run it; M=6 and M=4 for the levels below and above the tabulated ones.
  std::mt19937 rng(31);
  SearchBuffers buffers;  // reused across sizes and searches, as the scan reuses them
  for (const auto& [m, n] : {std::pair{5, 16}, std::pair{6, 10}, std::pair{4, 12}}) {
    SearchProblem problem;
    problem.target_geodesics = isopart_test::random_metric(n, rng);
    // A rescaled, perturbed copy of some of the target's samples: a near-isometric part.
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = (7 * i + 3) % n;
    std::normal_distribution<double> noise(0, 0.03);
    problem.source_geodesics.resize(m, m);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j <= i; ++j)
        problem.source_geodesics(i, j) = problem.source_geodesics(j, i) =
            i == j ? 0.0 : 0.37 * problem.target_geodesics(order[i], order[j]) * (1 + noise(rng));
    problem.k = 40;
    const std::vector<SparseMap> all = k_best_maps_brute_force(problem);
    REQUIRE(all.size() == 40);
    for (int k : {1, 5, 40})
      for (double worst : {std::numeric_limits<double>::infinity(), all[2].distortion,
                           all[0].distortion, std::nextafter(all[0].distortion, 0.0)}) {
        INFO("M=" << m << " N=" << n << " K=" << k << " worst wanted " << worst);
        problem.k = k;
        problem.worst_wanted = worst;
        std::vector<SparseMap> expected;
        for (const SparseMap& map : all)
          if (static_cast<int>(expected.size()) < k && map.distortion <= worst)
            expected.push_back(map);
        for (int repeat = 0; repeat < 2; ++repeat)
          require_same(expected, k_best_maps_branch_and_bound(problem, buffers));
        require_same(expected, k_best_maps_branch_and_bound(problem));
      }
    CHECK(all[0].target_of == std::vector<int>(order.begin(), order.begin() + m));
  }
}
