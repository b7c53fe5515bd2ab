// D_iso^(1), D_iso^(2), kappa and D̂_iso against their definitions (eqs. 1-7).
#include <catch2/catch.hpp>
#include <random>

#include "distortion.hpp"

using namespace isopart;

namespace {

// Distances between random points in the plane: a metric with no symmetry.
Eigen::MatrixXd random_distances(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> coordinate(-1, 1);
  std::vector<Eigen::Vector2d> points(n);
  for (auto& p : points) p = {coordinate(rng), coordinate(rng)};
  Eigen::MatrixXd d(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) d(i, j) = (points[i] - points[j]).norm();
  return d;
}

IndexPairs identity_map(int n) {
  IndexPairs map;
  for (int i = 0; i < n; ++i) map.emplace_back(i, i);
  return map;
}

}  // namespace

TEST_CASE("geodesic ratio is symmetric and at least one", "[distortion]") {
  CHECK(geodesic_ratio(2, 1) == 2);
  CHECK(geodesic_ratio(1, 2) == 2);
  CHECK(geodesic_ratio(3, 3) == 1);
  CHECK(std::isfinite(geodesic_ratio(0, 1)));
}

TEST_CASE("D_iso^(1) is zero against a uniformly scaled copy and scale invariant", "[distortion]") {
  std::mt19937 rng(7);
  const Eigen::MatrixXd g = random_distances(8, rng);
  const IndexPairs identity = identity_map(8);
  CHECK(scale_invariant_distortion(g, 0.37 * g, identity) == Approx(0).margin(1e-12));

  IndexPairs shuffled = identity;  // a wrong map has a positive distortion
  std::swap(shuffled[1].second, shuffled[5].second);
  const double wrong = scale_invariant_distortion(g, g, shuffled);
  CHECK(wrong > 0.01);
  // Rescaling either side leaves it unchanged (1e-6 relative).
  CHECK(scale_invariant_distortion(13.0 * g, g, shuffled) == Approx(wrong).epsilon(1e-6));
  CHECK(scale_invariant_distortion(g, 0.002 * g, shuffled) == Approx(wrong).epsilon(1e-6));
}

TEST_CASE("D_iso^(1) equals a hand computation on four points", "[distortion]") {
  // Source distances and target distances with one pair stretched by 2.
  Eigen::MatrixXd s(4, 4), t(4, 4);
  s << 0, 1, 1, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1, 1, 1, 0;
  t = s;
  t(0, 1) = t(1, 0) = 2;
  // rho(i; k) = 2 for the pair {0,1}, else 1. For i = 0: pairs of {1,2,3}:
  // |2-1| + |2-1| + |1-1| = 2 over 3 pairs. Same for i = 1. For i = 2 and 3 all ratios
  // are 1. D = (2/3 + 2/3 + 0 + 0) / 4 = 1/3.
  CHECK(scale_invariant_distortion(s, t, identity_map(4)) == Approx(1.0 / 3.0));
}

TEST_CASE("D_iso^(2) equals a hand computation and normalises by the set maximum", "[distortion]") {
  Eigen::MatrixXd s(3, 3), t(3, 3);
  s << 0, 1, 2, 1, 0, 1, 2, 1, 0;
  t = 10 * s;  // normalised geodesics coincide
  CHECK(normalized_geodesic_distortion(s, t, identity_map(3)) == Approx(0).margin(1e-15));
  t(0, 1) = t(1, 0) = 20;  // now target max is 20: normalised t = [0 1 1; 1 0 .5; 1 .5 0]
  // s normalised = [0 .5 1; .5 0 .5; 1 .5 0]. |diff|: (0,1) .5, (0,2) 0, (1,2) 0.
  // d_0 = (.5 + 0)/2, d_1 = (.5 + 0)/2, d_2 = 0. D = (.25 + .25 + 0) / 3 = 1/6.
  CHECK(normalized_geodesic_distortion(s, t, identity_map(3)) == Approx(1.0 / 6.0));
}

TEST_CASE("kappa recovers the scale of the source relative to the target", "[distortion]") {
  std::mt19937 rng(3);
  const Eigen::MatrixXd g = random_distances(5, rng);
  CHECK(scale_factor(0.37 * g, g, identity_map(5)) == Approx(0.37));
  CHECK(scale_factor(g, 4.0 * g, identity_map(5)) == Approx(0.25));
}

TEST_CASE("dense distortion is zero for an isometry at the right kappa only", "[distortion]") {
  std::mt19937 rng(5);
  const Eigen::MatrixXd g = random_distances(20, rng);
  const double target_max = g.maxCoeff();
  CHECK(dense_distortion(2.5 * g, g, identity_map(20), 2.5, target_max) == Approx(0).margin(1e-12));
  CHECK(dense_distortion(2.5 * g, g, identity_map(20), 2.0, target_max) > 0.01);
}
