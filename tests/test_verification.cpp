// The verification score, the robust scale and the refinement: against analytic truth on
// primitives (a disc's boundary, a sphere's self-map) and against brute force (kappa).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "distortion.hpp"
#include "map_refinement.hpp"
#include "primitive_meshes.hpp"
#include "scan_boundary.hpp"
#include "shape_descriptor.hpp"
#include "verification.hpp"

using namespace isopart;

namespace {

// The sample correspondence of `source` into `target` through shared file vertex ids: each
// source sample to the target sample nearest (in space) to its true image.
std::vector<std::pair<int, int>> true_pairs(const ShapeDescriptor& source,
                                            const ShapeDescriptor& target, double scale,
                                            int source_count, int target_count) {
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < source_count; ++i) {
    int best = 0;
    for (int j = 1; j < target_count; ++j)
      if ((target.sample_positions[j] * scale - source.sample_positions[i]).norm() <
          (target.sample_positions[best] * scale - source.sample_positions[i]).norm())
        best = j;
    pairs.emplace_back(i, best);
  }
  return pairs;
}

}  // namespace

TEST_CASE("boundary distances: a disc's samples lie their radial gap from the rim",
          "[verification]") {
  const Mesh disc = flat_disc(1.0, 12);
  const std::vector<int> boundary = boundary_vertices(disc);
  CHECK(boundary.size() == 6 * 12);  // the outer ring
  std::vector<int> all(disc.vertex_count());
  for (int v = 0; v < disc.vertex_count(); ++v) all[v] = v;
  const std::vector<double> distances = boundary_distances(disc, boundary, all);
  for (int v = 0; v < disc.vertex_count(); ++v) {
    const double radial = 1.0 - disc.positions[v].norm();
    // The nearest rim vertex is at least the radial gap away and at most half a rim edge
    // further (rim vertices are 2 pi / 72 apart).
    CHECK(distances[v] >= radial - 1e-9);
    CHECK(distances[v] <= radial + std::numbers::pi / 72 + 1e-9);
  }
  const std::vector<double> closed =
      boundary_distances(icosphere(2), boundary_vertices(icosphere(2)), {0, 1, 2});
  for (const double d : closed) CHECK(std::isinf(d));
}

TEST_CASE("robust kappa is the least summed absolute pair error (brute force)", "[verification]") {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(0.5, 2.0);
  const int n = 9;
  Eigen::MatrixXd gs = Eigen::MatrixXd::Zero(n, n), gt = Eigen::MatrixXd::Zero(n, n);
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      gt(a, b) = gt(b, a) = uniform(random);
      // 0.4 times the target, with noise on some pairs and two wild outliers.
      gs(a, b) = gs(b, a) = 0.4 * gt(a, b) * (1 + 0.05 * (uniform(random) - 1.25));
    }
  gs(0, 1) = gs(1, 0) = 5.0;
  gs(2, 3) = gs(3, 2) = 0.01;
  std::vector<std::pair<int, int>> identity;
  for (int i = 0; i < n; ++i) identity.emplace_back(i, i);
  const auto cost = [&](double kappa) {
    double sum = 0;
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) sum += std::abs(gs(a, b) / kappa - gt(a, b));
    return sum;
  };
  const double kappa = robust_scale_factor(gs, gt, identity);
  CHECK(kappa == Approx(0.4).epsilon(0.05));
  for (double k = 0.2; k < 0.8; k += 0.0005) CHECK(cost(kappa) <= cost(k) + 1e-9);
}

TEST_CASE("robust kappa by selection equals the sorted weighted quantile", "[verification]") {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> uniform(0.5, 2.0);
  std::uniform_int_distribution<int> level(1, 4);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 12;
    Eigen::MatrixXd gs = Eigen::MatrixXd::Zero(n, n), gt = Eigen::MatrixXd::Zero(n, n);
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) {
        // Coarse values give many equal ratios and weights: ties exercise the selection.
        gs(a, b) = gs(b, a) = trial % 2 ? uniform(random) : level(random);
        gt(a, b) = gt(b, a) = trial % 2 ? uniform(random) : level(random);
      }
    std::vector<std::pair<int, int>> identity;
    for (int i = 0; i < n; ++i) identity.emplace_back(i, i);
    // Reference: sort the (g_T / g_S, g_S) pairs, the first ratio reaching the share q of
    // the weight (q = 0.5: the weighted median).
    std::vector<std::pair<double, double>> ratios;
    double total = 0;
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) {
        ratios.emplace_back(gt(a, b) / gs(a, b), gs(a, b));
        total += gs(a, b);
      }
    std::sort(ratios.begin(), ratios.end());
    double previous = std::numeric_limits<double>::infinity();
    for (const double q : {0.2, 0.5, 0.65, 0.8}) {
      double below = 0, expected = 0;
      for (const auto& [ratio, weight] : ratios) {
        below += weight;
        if (below >= q * total) {
          expected = 1 / ratio;
          break;
        }
      }
      const double kappa = q == 0.5 ? robust_scale_factor(gs, gt, identity)
                                    : robust_scale_factor(gs, gt, identity, q);
      CHECK(kappa == Approx(expected).epsilon(1e-12));
      CHECK(kappa <= previous);  // a higher share: a larger ratio, a smaller kappa
      previous = kappa;
    }
  }
}

TEST_CASE("verification: the true self-map of a sphere verifies, a scrambled one does not",
          "[verification]") {
  const ShapeDescriptor sphere = describe_shape(icosphere(3), DescriptorParams{});
  const double radius = sphere.dense_radius();
  const int count = sphere.samples.prefix_with_radius(radius);
  REQUIRE(count >= 20);
  const DenseSets sets{count, count, radius};
  std::vector<std::pair<int, int>> identity;
  for (int i = 0; i < count; ++i) identity.emplace_back(i, i);
  const Verification right = verify_correspondence(sphere, sphere, identity, 1.0, sets);
  CHECK(right.inliers == count);
  CHECK(right.unexplained == 0);
  CHECK(right.score == Approx(1.0));
  CHECK(right.fit == Approx(0.0).margin(1e-12));

  std::vector<std::pair<int, int>> scrambled = identity;
  std::mt19937 random(3);
  std::vector<int> targets(count);
  for (int i = 0; i < count; ++i) targets[i] = i;
  std::shuffle(targets.begin(), targets.end(), random);
  for (int i = 0; i < count; ++i) scrambled[i].second = targets[i];
  const Verification wrong = verify_correspondence(sphere, sphere, scrambled, 1.0, sets);
  CHECK(wrong.score < 0.3);
  CHECK(wrong.fit > 10 * right.fit + 0.02);

  // The right map at the wrong scale is inconsistent over long pairs.
  const Verification rescaled = verify_correspondence(sphere, sphere, identity, 1.3, sets);
  CHECK(rescaled.score < right.score);
}

TEST_CASE(
    "verification: a closed scan that covers only part of the target leaves it "
    "unexplained; the same piece with its cut known does not",
    "[verification]") {
  // Source: the sphere's samples of one hemisphere, matched to themselves. Said to be
  // closed (no boundary), the rest of the sphere is unexplained; with the cut's distances
  // it is not.
  ShapeDescriptor sphere = describe_shape(icosphere(3), DescriptorParams{});
  const double radius = sphere.dense_radius();
  const int count = sphere.samples.prefix_with_radius(radius);
  std::vector<std::pair<int, int>> hemisphere;
  for (int i = 0; i < count; ++i)
    if (sphere.sample_positions[i].z() > 0.1) hemisphere.emplace_back(i, i);
  REQUIRE(hemisphere.size() >= 8);
  const DenseSets sets{static_cast<int>(hemisphere.size()), count, radius};
  const Verification closed = verify_correspondence(sphere, sphere, hemisphere, 1.0, sets);
  CHECK(closed.inliers == static_cast<int>(hemisphere.size()));
  CHECK(closed.unexplained >= 5);
  CHECK(closed.score < 0.8);

  ShapeDescriptor cut = sphere;
  cut.sample_boundary_distances.assign(cut.samples.size(), 0.0);
  for (int i = 0; i < cut.samples.size(); ++i)
    cut.sample_boundary_distances[i] = std::max(0.0, cut.sample_positions[i].z());
  const Verification open = verify_correspondence(cut, sphere, hemisphere, 1.0, sets);
  CHECK(open.unexplained < closed.unexplained);
  CHECK(open.score > closed.score);
}

TEST_CASE(
    "refinement: from five true pairs of a rescaled ellipsoid the dense map and kappa "
    "are recovered",
    "[verification]") {
  // A lopsided ellipsoid, without the sphere's or the ellipsoid's symmetries: its
  // farthest-point sequence does not hinge on round-off between tied vertices.
  Mesh ball = icosphere(3);
  for (auto& p : ball.positions)
    p = Eigen::Vector3d(p.x() * (1 + 0.3 * p.z()),
                        0.7 * p.y() * (1 + 0.2 * p.x()) + 0.2 * p.y() * p.y(), 0.45 * p.z());
  const ShapeDescriptor target = describe_shape(ball, DescriptorParams{});
  Mesh small = ball;
  for (auto& p : small.positions) p *= 0.37;
  const ShapeDescriptor source = describe_shape(small, DescriptorParams{});
  const double radius = target.dense_radius();
  const int source_count = source.samples.prefix_with_radius(0.37 * radius);
  const int target_count = target.samples.prefix_with_radius(radius);
  const auto truth = true_pairs(source, target, 0.37, source_count, target_count);
  const std::vector<std::pair<int, int>> seed(truth.begin(), truth.begin() + 5);
  // The seed's own kappa (eq. 6), as the matcher passes it.
  const double seed_kappa = scale_factor(source.samples.geodesics, target.samples.geodesics, seed);
  const RefinedMap map = refine_dense_map(source, target, seed, seed_kappa, radius);
  CHECK(map.kappa == Approx(0.37).epsilon(0.03));
  INFO("pairs " << map.pairs.size() << " inliers " << map.verification.inliers << " unexplained "
                << map.verification.unexplained << " consistency "
                << map.verification.pair_consistency << " rounds " << map.rounds << " source "
                << map.source_dense_samples << " target " << map.target_dense_samples);
  CHECK(map.verification.score > 0.9);
  int right = 0;
  for (const auto& [s, t] : map.pairs)
    right +=
        (target.sample_positions[t] * 0.37 - source.sample_positions[s]).norm() < 0.37 * radius;
  CHECK(right >= 0.8 * map.pairs.size());
}
