// The local area balance of a dense map: zero for a shape against itself, near zero
// against a uniformly scaled copy (kappa takes the scale out), and large between two
// spindles of one length whose girth differs by a factor of two (a ball that wraps round
// the thin one covers less of it than the same ball on the thick one); none for a scan
// with every sample near its boundary.
#include <catch2/catch.hpp>
#include <cmath>

#include "area_balance.hpp"
#include "shape_descriptor.hpp"
#include "spindle_fixture.hpp"

using namespace isopart;
using namespace isopart::testing;

TEST_CASE("area balance: a shape against itself balances exactly", "[area_balance]") {
  const ShapeDescriptor shape = describe_shape(spindle_of_girth(0.1), {});
  const int count = shape.samples.prefix_with_radius(shape.dense_radius());
  std::vector<std::pair<int, int>> identity;
  for (int i = 0; i < count; ++i) identity.emplace_back(i, i);
  const std::optional<double> imbalance = area_imbalance(shape, shape, identity, 1.0);
  REQUIRE(imbalance);
  CHECK(*imbalance == 0.0);
}

TEST_CASE("area balance: kappa takes a uniform scale out, girth stays", "[area_balance]") {
  const ShapeDescriptor target = describe_shape(spindle_of_girth(thick_axes.x()), {});
  const int count = target.samples.prefix_with_radius(target.dense_radius());

  // The target scaled by 2.5, each sample to the one nearest its preimage: the spindle's
  // rotational symmetry leaves ties that the two samplings break apart, so balls of a few
  // samples differ by one now and then (0.08 measured).
  const double scale = 2.5;
  const ShapeDescriptor copy = describe_shape(scaled(spindle_of_girth(thick_axes.x()), scale), {});
  const std::optional<double> scaled_imbalance = area_imbalance(
      copy, target, pairs_by_direction(copy, scale * thick_axes, target, thick_axes, count), scale);
  REQUIRE(scaled_imbalance);
  CHECK(*scaled_imbalance < 0.15);

  const ThinOnThick thin;
  CHECK(thin.kappa == Approx(1.0).epsilon(0.1));
  const std::optional<double> thin_imbalance =
      area_imbalance(thin.scan, thin.target, thin.pairs, thin.kappa);
  REQUIRE(thin_imbalance);
  CHECK(*thin_imbalance > 0.3);  // 0.45 measured
  CHECK(*thin_imbalance > 4 * *scaled_imbalance);
}

TEST_CASE("area balance: only balls inside the scan count, the largest radius first",
          "[area_balance]") {
  ThinOnThick thin;
  const double r = thin.target.dense_radius();
  const std::optional<double> two =
      area_imbalance(thin.scan, thin.target, thin.pairs, thin.kappa, {.ball_radii = {2.0}});
  const std::optional<double> three =
      area_imbalance(thin.scan, thin.target, thin.pairs, thin.kappa, {.ball_radii = {3.0}});
  REQUIRE(two);
  REQUIRE(three);
  CHECK(*two != *three);
  CHECK(*area_imbalance(thin.scan, thin.target, thin.pairs, thin.kappa) == *three);

  // Every sample 2.5 r from a boundary: the balls of 3 r reach it, those of 2 r do not.
  thin.scan.sample_boundary_distances.assign(thin.scan.samples.size(), 2.5 * thin.kappa * r);
  const std::optional<double> near_boundary =
      area_imbalance(thin.scan, thin.target, thin.pairs, thin.kappa);
  REQUIRE(near_boundary);
  CHECK(*near_boundary == *two);

  // Every sample within r of a boundary: no ball fits.
  thin.scan.sample_boundary_distances.assign(thin.scan.samples.size(), thin.kappa * r);
  CHECK_FALSE(area_imbalance(thin.scan, thin.target, thin.pairs, thin.kappa));
}
