// Decimation against analytic truth: the decimated sphere and disc keep their topology,
// their vertices (none moved) and their geodesics; describe_shape above its vertex budget
// gives samples of the input mesh whose geodesics are great circles.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <numbers>

#include "decimation.hpp"
#include "geodesics.hpp"
#include "primitive_meshes.hpp"
#include "scan_boundary.hpp"
#include "shape_descriptor.hpp"

using namespace isopart;

namespace {

// Euler characteristic V - E + F, and whether every edge has one face (boundary) or two.
std::pair<int, bool> euler_and_manifold(const Mesh& mesh) {
  std::map<std::pair<int, int>, int> faces_of_edge;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      ++faces_of_edge[{std::min(a, b), std::max(a, b)}];
    }
  bool manifold = true;
  for (const auto& [edge, count] : faces_of_edge) manifold = manifold && count <= 2;
  const int euler =
      mesh.vertex_count() - static_cast<int>(faces_of_edge.size()) + mesh.face_count();
  return {euler, manifold};
}

// Every decimated vertex is the input vertex it names, at the same place.
void check_vertices_kept(const Mesh& fine, const DecimatedMesh& coarse) {
  REQUIRE(coarse.fine_vertex.size() == coarse.mesh.positions.size());
  for (int v = 0; v < coarse.mesh.vertex_count(); ++v) {
    const int f = coarse.fine_vertex[v];
    REQUIRE((f >= 0 && f < fine.vertex_count()));
    CHECK(coarse.mesh.positions[v] == fine.positions[f]);
    CHECK(coarse.mesh.file_vertex_id(v) == fine.file_vertex_id(f));
  }
}

double great_circle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

}  // namespace

TEST_CASE("a decimated sphere is a closed sphere of the budget's size with its geodesics",
          "[decimation]") {
  const Mesh sphere = icosphere(6);  // 40,962 vertices
  const std::optional<DecimatedMesh> coarse = decimated(sphere, 10000);
  REQUIRE(coarse);
  CHECK(coarse->mesh.vertex_count() > 9000);
  CHECK(coarse->mesh.vertex_count() <= 10100);
  const auto [euler, manifold] = euler_and_manifold(coarse->mesh);
  CHECK(manifold);
  CHECK(euler == 2);
  CHECK(boundary_vertices(coarse->mesh).empty());
  check_vertices_kept(sphere, *coarse);

  // Heat-method distances from one vertex against great circles. Measured: mean 0.9%, max
  // 11% (near the source); the regular 10,242-vertex icosphere has 0.7% and 4.4%.
  const std::vector<double> distance =
      make_geodesic_solver(coarse->mesh, GeodesicBackend::heat)->distances_from(0);
  double mean = 0;
  int counted = 0;
  for (int v = 0; v < coarse->mesh.vertex_count(); ++v) {
    const double exact = great_circle(coarse->mesh.positions[0], coarse->mesh.positions[v]);
    if (exact < 0.3) continue;
    mean += std::abs(distance[v] - exact) / exact;
    ++counted;
  }
  mean /= counted;
  INFO("mean relative error " << mean);
  CHECK(mean < 0.015);
}

// The unit disc lifted onto the paraboloid z = a (x^2 + y^2): curved, so that no three
// vertices line up, with its rim on the unit circle at height a.
Mesh paraboloid_cap(double a, int rings) {
  Mesh cap = flat_disc(1.0, rings);
  for (auto& p : cap.positions) p.z() = a * (p.x() * p.x() + p.y() * p.y());
  return cap;
}

TEST_CASE("a decimated paraboloid cap keeps its rim on the circle and its area", "[decimation]") {
  const double a = 0.3;
  const Mesh cap = paraboloid_cap(a, 60);
  REQUIRE(cap.vertex_count() > 8000);
  const std::optional<DecimatedMesh> coarse = decimated(cap, 2000);
  REQUIRE(coarse);
  CHECK(coarse->mesh.vertex_count() < 2500);
  check_vertices_kept(cap, *coarse);
  const auto [euler, manifold] = euler_and_manifold(coarse->mesh);
  CHECK(manifold);
  CHECK(euler == 1);  // still a disc: no hole opened
  const std::vector<int> rim = boundary_vertices(coarse->mesh);
  CHECK(rim.size() > 20);
  for (int v : rim) {
    const Eigen::Vector3d& p = coarse->mesh.positions[v];
    CHECK(std::hypot(p.x(), p.y()) == Approx(1.0).margin(1e-9));
  }
  // Area of the cap: pi / (6 a^2) ((1 + 4 a^2)^(3/2) - 1) = 3.409. Measured: 3.410.
  const double exact = std::numbers::pi / (6 * a * a) * (std::pow(1 + 4 * a * a, 1.5) - 1);
  CHECK(surface_area(coarse->mesh) == Approx(exact).epsilon(0.01));
}

TEST_CASE("a decimation of a flat disc is refused or stays a disc", "[decimation]") {
  // On a plane every collapse costs nothing, and three vertices can end up on one line:
  // the zero-area triangle the cleaning drops would open a hole. Such a result is refused.
  const Mesh disc = flat_disc(1.0, 60);
  const std::optional<DecimatedMesh> coarse = decimated(disc, 2000);
  if (coarse) {
    CHECK(euler_and_manifold(coarse->mesh).first == 1);
    for (int v : boundary_vertices(coarse->mesh))
      CHECK(coarse->mesh.positions[v].norm() == Approx(1.0).margin(1e-9));
  }
}

TEST_CASE("a mesh within the budget comes back whole", "[decimation]") {
  const Mesh sphere = icosphere(3);
  const std::optional<DecimatedMesh> same = decimated(sphere, sphere.vertex_count());
  REQUIRE(same);
  CHECK(same->mesh.positions == sphere.positions);
  CHECK(same->mesh.triangles == sphere.triangles);
  for (int v = 0; v < sphere.vertex_count(); ++v) CHECK(same->fine_vertex[v] == v);
}

TEST_CASE("describe_shape above its vertex budget samples the input mesh, on great circles",
          "[decimation]") {
  const Mesh sphere = icosphere(6);  // 40,962 vertices, described on 12,000
  const ShapeDescriptor shape = describe_shape(sphere, DescriptorParams{}, 12000);
  CHECK(shape.vertex_count == sphere.vertex_count());
  const int u = shape.samples.size();
  REQUIRE(u > 50);
  double worst = 0;
  for (int i = 0; i < u; ++i) {
    const int v = shape.samples.vertices[i];
    REQUIRE((v >= 0 && v < sphere.vertex_count()));
    CHECK(shape.sample_positions[i] == sphere.positions[v]);
    CHECK(shape.sample_file_vertex_ids[i] == sphere.file_vertex_id(v));
    CHECK(shape.sample_normals[i].dot(sphere.positions[v]) > 0.99);  // outward unit normal
    for (int j = 0; j < i; ++j) {
      const double exact =
          great_circle(sphere.positions[v], sphere.positions[shape.samples.vertices[j]]);
      if (exact > 0.3)
        worst = std::max(worst, std::abs(shape.samples.geodesics(i, j) - exact) / exact);
    }
  }
  // The decimated sphere's area, and so the dense radius, within 0.5% of 4 pi.
  CHECK(shape.area == Approx(4 * std::numbers::pi).epsilon(0.005));
  INFO("largest relative geodesic error " << worst);
  CHECK(worst < 0.05);
}
