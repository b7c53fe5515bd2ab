// The pair signature and the survivors it picks: a pair on a plane lands in the bin the
// definition gives, a scaled and turned copy has the same signature, the distance is 0
// for equal signatures and 2 for disjoint ones; the signature ranking equals sorting every
// shape by distance (brute force), and stage 1's order merged from any split of the blocks
// equals the order over all of them (what a sharded query relies on).
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "pair_signature.hpp"
#include "query_run.hpp"
#include "signature_ranking.hpp"
#include "test_random_metric.hpp"

using namespace isopart;
using isopart_test::random_metric;

namespace {

// n points with unit normals and geodesics no shorter than their chords.
struct Samples {
  std::vector<Eigen::Vector3d> positions, normals;
  Eigen::MatrixXd geodesics;
};

Samples random_samples(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> coordinate(-1, 1), stretch(1, 1.6);
  Samples s;
  for (int i = 0; i < n; ++i) {
    s.positions.emplace_back(coordinate(rng), coordinate(rng), coordinate(rng));
    s.normals.push_back(
        Eigen::Vector3d(coordinate(rng), coordinate(rng), coordinate(rng)).normalized());
  }
  s.geodesics = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      s.geodesics(i, j) = s.geodesics(j, i) =
          (s.positions[i] - s.positions[j]).norm() * stretch(rng);
  return s;
}

}  // namespace

TEST_CASE("pair signature: the bin of a plane pair, invariance, distance", "[pair_signature]") {
  const PairSignatureBins bins;
  REQUIRE(bins.size() == 8 * 21 * 6);
  // Two points of the plane z = 0, normals up: rho = 1 (last rho bin), u = v = 0 (the bin
  // of [0, 1/3) of six over [-1, 1], the fourth), w = 1 (last w bin).
  const std::vector<float> plane = pair_signature({{0, 0, 0}, {1, 0, 0}}, {{0, 0, 1}, {0, 0, 1}},
                                                  Eigen::MatrixXd{{0, 1}, {1, 0}});
  const int triangle = 21, iu = 3, iv = 3;
  const int expected = ((7 * triangle) + iv * (iv + 1) / 2 + iu) * 6 + 5;
  CHECK(plane[static_cast<std::size_t>(expected)] == 1.0f);
  double sum = 0;
  for (float x : plane) sum += x;
  CHECK(sum == Approx(1.0));

  std::mt19937 rng(3);
  Samples s = random_samples(60, rng);
  // Scaled by 2 and turned a quarter about z: exact in floating point, so bin for bin equal.
  Samples turned = s;
  for (auto* vectors : {&turned.positions, &turned.normals})
    for (Eigen::Vector3d& v : *vectors) v = Eigen::Vector3d(-v.y(), v.x(), v.z());
  for (Eigen::Vector3d& p : turned.positions) p *= 2;
  turned.geodesics *= 2;
  const std::vector<float> a = pair_signature(s.positions, s.normals, s.geodesics);
  const std::vector<float> b = pair_signature(turned.positions, turned.normals, turned.geodesics);
  CHECK(a == b);
  CHECK(signature_distance(a, b) == 0.0);
  CHECK(signature_distance(a, plane) > 0.0);
  // Disjoint supports: 2.
  std::vector<float> p(10, 0.0f), q(10, 0.0f);
  p[0] = 1;
  q[1] = 1;
  CHECK(signature_distance(p, q) == Approx(2.0));
  // Brute force of the chi-square sum.
  double brute = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] + plane[i] > 0) brute += std::pow(a[i] - plane[i], 2) / (a[i] + plane[i]);
  CHECK(signature_distance(a, plane) == Approx(brute));
  CHECK_THROWS(signature_distance(p, a));
}

TEST_CASE("signature ranking equals sorting every shape by distance", "[pair_signature][query]") {
  std::mt19937 rng(11);
  std::vector<ExtremityBlock> blocks(50);
  std::uniform_real_distribution<float> weight(0, 1);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    blocks[b].name = fmt::format("shape{}", 100 + b);
    blocks[b].geodesics = random_metric(b % 9 == 0 ? 4 : 10, rng);  // some too small for M = 5
    blocks[b].pair_signature.resize(40);
    for (float& x : blocks[b].pair_signature) x = weight(rng);
  }
  blocks[20].pair_signature.clear();                      // no signature: never picked
  blocks[31].pair_signature = blocks[30].pair_signature;  // a tie, broken by name
  const std::vector<float> scan = blocks[30].pair_signature;
  const Eigen::MatrixXd query = blocks[7].geodesics.topLeftCorner(5, 5);
  RankingParams params;
  params.top = 12;
  const std::vector<SignatureRanked> ranked = rank_by_signature(query, scan, blocks, params);

  std::vector<std::pair<double, std::string>> brute;
  for (const ExtremityBlock& b : blocks)
    if (!b.pair_signature.empty() && b.geodesics.rows() >= 5)
      brute.emplace_back(signature_distance(scan, b.pair_signature), b.name);
  std::sort(brute.begin(), brute.end());
  REQUIRE(ranked.size() == 12);
  for (std::size_t r = 0; r < ranked.size(); ++r) {
    CHECK(blocks[ranked[r].block].name == brute[r].second);
    CHECK(ranked[r].distance == brute[r].first);
  }
  CHECK(blocks[ranked[0].block].name == "shape130");
  CHECK(blocks[ranked[1].block].name == "shape131");
  // Each shape's map is the one the paper's stage 1 finds for it.
  RankingParams all;
  all.top = static_cast<int>(blocks.size());
  all.exhaustive = true;
  const std::vector<RankedShape> exhaustive = rank_shapes(query, blocks, all);
  for (const SignatureRanked& r : ranked)
    for (const RankedShape& e : exhaustive)
      if (e.block == r.block) CHECK(e.best.distortion == r.best.distortion);
}

TEST_CASE("stage 1's order from any split of the blocks equals the order over all of them",
          "[pair_signature][query]") {
  std::mt19937 rng(17);
  std::vector<ExtremityBlock> blocks(60);
  std::uniform_real_distribution<float> weight(0, 1);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    blocks[b].name = fmt::format("s{}", b);
    blocks[b].geodesics = random_metric(9, rng);
    blocks[b].pair_signature.resize(30);
    for (float& x : blocks[b].pair_signature) x = weight(rng);
  }
  const std::vector<float> scan = blocks[4].pair_signature;
  const Eigen::MatrixXd query = blocks[9].geodesics.topLeftCorner(5, 5) * 0.5;
  for (const SurvivorSelection selection :
       {SurvivorSelection::both, SurvivorSelection::pair_signature,
        SurvivorSelection::distortion}) {
    QueryParams params;
    params.top = 9;
    params.survivors = 6;
    params.survivors_by = selection;
    const std::vector<QueryHit> whole =
        stage_one_order(stage_one_candidates(query, scan, blocks, params, nullptr), params);
    REQUIRE(whole.size() == 9);
    // Three shards, merged as a sharded query merges its ranks' candidates.
    std::vector<QueryHit> merged;
    for (int shard = 0; shard < 3; ++shard) {
      std::vector<ExtremityBlock> part;
      for (std::size_t b = shard; b < blocks.size(); b += 3) part.push_back(blocks[b]);
      for (QueryHit& hit : stage_one_candidates(query, scan, part, params, nullptr))
        merged.push_back(std::move(hit));
    }
    const std::vector<QueryHit> split = stage_one_order(std::move(merged), params);
    REQUIRE(split.size() == whole.size());
    for (std::size_t r = 0; r < whole.size(); ++r) CHECK(split[r].name == whole[r].name);
    if (selection == SurvivorSelection::both) {
      CHECK(whole[0].name == "s4");  // the least signature distance first,
      CHECK(whole[1].name == "s9");  // then the least distortion
    }
  }
}

TEST_CASE("stage 1 over a store without signatures is the paper's order",
          "[pair_signature][query]") {
  std::mt19937 rng(29);
  std::vector<ExtremityBlock> blocks(30);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    blocks[b].name = fmt::format("old{}", b);
    blocks[b].geodesics = random_metric(9, rng);  // no pair_signature: a version-4 store
  }
  const std::vector<float> scan(30, 1.0f / 30);
  const Eigen::MatrixXd query = blocks[12].geodesics.topLeftCorner(5, 5);
  QueryParams both;
  both.top = 25;
  both.survivors = 5;
  QueryParams paper = both;
  paper.survivors_by = SurvivorSelection::distortion;
  const auto a = stage_one_order(stage_one_candidates(query, scan, blocks, both, nullptr), both);
  const auto b = stage_one_order(stage_one_candidates(query, scan, blocks, paper, nullptr), paper);
  REQUIRE(a.size() == 25);
  REQUIRE(a.size() == b.size());
  for (std::size_t r = 0; r < a.size(); ++r) CHECK(a[r].name == b[r].name);
  CHECK(a[0].name == "old12");
}
