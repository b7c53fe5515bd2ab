// The chord balance of a dense map against analytic truth: on a sphere the chord of an
// arc of angle theta is 2 sin(theta / 2), on a plane it is the geodesic; it is scale free;
// and two spindles of one length and other girths bend apart where a ball of area sees
// them apart.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "chord_balance.hpp"
#include "geodesics.hpp"
#include "shape_descriptor.hpp"
#include "spindle_fixture.hpp"

using namespace isopart;
using namespace isopart::testing;

namespace {

// A descriptor of the given sample positions and geodesics (dense radius 1).
ShapeDescriptor descriptor_of(std::vector<Eigen::Vector3d> positions, Eigen::MatrixXd geodesics) {
  ShapeDescriptor shape;
  shape.area =
      std::numbers::pi / (shape.params.dense_radius_factor * shape.params.dense_radius_factor);
  shape.samples.geodesics = std::move(geodesics);
  shape.sample_positions = std::move(positions);
  return shape;
}

// Points on the unit sphere spread from the north pole to past the equator.
std::vector<Eigen::Vector3d> sphere_points() {
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < 12; ++k) {
    const double polar = 0.25 * k, azimuth = 2.4 * k;  // polar angles 0 .. 2.75
    points.emplace_back(std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth),
                        std::cos(polar));
  }
  return points;
}

std::vector<std::pair<int, int>> identity_pairs(int count) {
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < count; ++i) pairs.emplace_back(i, i);
  return pairs;
}

// The sphere's samples as the scan (great-circle geodesics) and a plane's as the target
// (geodesic = chord), each scan sample matched to the plane sample of its own number.
struct SphereOnPlane {
  ShapeDescriptor sphere, plane;
  std::vector<double> angles;  // of each pair (a < b) of sphere samples
  SphereOnPlane() {
    const std::vector<Eigen::Vector3d> s = sphere_points();
    const int n = static_cast<int>(s.size());
    Eigen::MatrixXd arcs(n, n), flat(n, n);
    std::vector<Eigen::Vector3d> p;
    for (int i = 0; i < n; ++i) p.emplace_back(0.3 * i, 0.1 * i * i, 0.0);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        arcs(i, j) = std::acos(std::clamp(s[i].dot(s[j]), -1.0, 1.0));
        flat(i, j) = (p[i] - p[j]).norm();
        if (i < j) angles.push_back(arcs(i, j));
      }
    sphere = descriptor_of(s, arcs);
    plane = descriptor_of(p, flat);
  }
};

}  // namespace

TEST_CASE("chord balance: a sphere against a plane, the closed form of the chord",
          "[chord_balance]") {
  const SphereOnPlane pair;
  const auto pairs = identity_pairs(static_cast<int>(pair.sphere.samples.geodesics.rows()));
  for (const double clamp : {0.15, 1.0}) {
    double expected = 0;
    for (const double theta : pair.angles)
      expected += std::min(std::abs(std::log(2 * std::sin(theta / 2) / theta)), clamp);
    expected /= static_cast<double>(pair.angles.size());
    const std::optional<double> imbalance =
        chord_imbalance(pair.sphere, pair.plane, pairs, {.max_pair_length = 1e9, .clamp = clamp});
    REQUIRE(imbalance);
    CHECK(*imbalance == Approx(expected).epsilon(1e-12));
    CHECK(*imbalance > 0.02);
  }
  // Scan and target the other way round: the same |log|.
  CHECK(*chord_imbalance(pair.plane, pair.sphere, pairs, {.max_pair_length = 1e9}) ==
        Approx(*chord_imbalance(pair.sphere, pair.plane, pairs, {.max_pair_length = 1e9})));
}

TEST_CASE("chord balance: scale free, and only pairs shorter than the limit count",
          "[chord_balance]") {
  SphereOnPlane pair;
  const auto pairs = identity_pairs(static_cast<int>(pair.sphere.samples.geodesics.rows()));
  const ChordBalanceParams all{.max_pair_length = 1e9};
  const double unscaled = *chord_imbalance(pair.sphere, pair.plane, pairs, all);
  ShapeDescriptor large = pair.sphere;
  large.samples.geodesics *= 3.7;
  for (Eigen::Vector3d& p : large.sample_positions) p *= 3.7;
  CHECK(*chord_imbalance(large, pair.plane, pairs, all) == Approx(unscaled).epsilon(1e-12));

  // Pairs at most 1.0 long on the target (its dense radius is 1): fewer, and by the
  // closed form only those.
  double expected = 0;
  int count = 0, k = 0;
  const int n = static_cast<int>(pair.plane.samples.geodesics.rows());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j, ++k)
      if (pair.plane.samples.geodesics(i, j) <= 1.0) {
        const double theta = pair.angles[k];
        expected += std::min(std::abs(std::log(2 * std::sin(theta / 2) / theta)), 0.15);
        ++count;
      }
  REQUIRE(count > 0);
  REQUIRE(count < static_cast<int>(pair.angles.size()));
  CHECK(*chord_imbalance(pair.sphere, pair.plane, pairs, {.max_pair_length = 1.0}) ==
        Approx(expected / count).epsilon(1e-12));
  // No pair short enough, or no positions: nothing to say.
  CHECK_FALSE(chord_imbalance(pair.sphere, pair.plane, pairs, {.max_pair_length = 1e-6}));
  pair.plane.sample_positions.clear();
  CHECK_FALSE(chord_imbalance(pair.sphere, pair.plane, pairs, all));
}

// `shape`'s samples carried to `mesh`, a mesh of the same connectivity: the same vertices,
// their positions and geodesics on `mesh` (a map of known truth, vertex to vertex).
ShapeDescriptor carried_to(const ShapeDescriptor& shape, const Mesh& mesh) {
  ShapeDescriptor carried = shape;
  carried.area = surface_area(mesh);
  const auto solver = make_geodesic_solver(mesh, GeodesicBackend::heat);
  const std::vector<int>& vertices = shape.samples.vertices;
  const int n = static_cast<int>(vertices.size());
  for (int i = 0; i < n; ++i) {
    const std::vector<double> field = solver->distances_from(vertices[i]);
    for (int j = 0; j < n; ++j) carried.samples.geodesics(i, j) = field[vertices[j]];
    carried.sample_positions[i] = mesh.positions[vertices[i]];
  }
  carried.samples.geodesics =
      0.5 * (carried.samples.geodesics + carried.samples.geodesics.transpose()).eval();
  return carried;
}

TEST_CASE("chord balance: a thin spindle bends apart from a thick one of its length",
          "[chord_balance]") {
  // One spindle's samples on itself, on a copy scaled by 2.5 and on a spindle twice as
  // thick (same connectivity, so each sample keeps its vertex: the true map).
  const Mesh thin = spindle_of_girth(thin_axes.x());
  const ShapeDescriptor sampled = describe_shape(thin, {});
  const int count = sampled.samples.prefix_with_radius(sampled.dense_radius());
  const std::vector<std::pair<int, int>> identity = identity_pairs(count);
  const ShapeDescriptor scan = carried_to(sampled, thin);
  const ShapeDescriptor larger = carried_to(sampled, scaled(thin, 2.5));
  const ShapeDescriptor thicker = carried_to(sampled, spindle_of_girth(thick_axes.x()));

  const std::optional<double> self = chord_imbalance(scan, scan, identity);
  const std::optional<double> scale = chord_imbalance(larger, scan, identity);
  const std::optional<double> girth = chord_imbalance(scan, thicker, identity);
  REQUIRE(self);
  REQUIRE(scale);
  REQUIRE(girth);
  CHECK(*self == 0.0);
  // The heat method's geodesics on the scaled copy differ by up to 0.14 % (its far field
  // lies below the solves' round-off, 0.0022 measured), the thicker spindle's chords by
  // far more (0.034 measured).
  CHECK(*scale < 0.005);
  CHECK(*girth > 0.02);
  CHECK(*girth > 5 * *scale);
}
