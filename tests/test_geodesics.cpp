// Geodesic backends against analytic distances: great circles on the unit sphere and
// straight lines on a flat disc.
#include <catch2/catch.hpp>
#include <cmath>

#include "geodesics.hpp"
#include "primitive_meshes.hpp"

using namespace isopart;

namespace {

struct ErrorSummary {
  double mean_relative = 0;
  double max_relative = 0;
  double min_signed_relative = 0;  // most negative (underestimate)
};

// Relative errors over vertices farther than `min_distance` from the source.
template <typename Truth>
ErrorSummary compare(const Mesh& mesh, GeodesicBackend backend, int source, Truth truth,
                     double min_distance) {
  const auto solver = make_geodesic_solver(mesh, backend);
  const std::vector<double> distance = solver->distances_from(source);
  ErrorSummary summary;
  int counted = 0;
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    const double exact = truth(mesh.positions[source], mesh.positions[v]);
    if (exact < min_distance) continue;
    const double relative = (distance[v] - exact) / exact;
    summary.mean_relative += std::abs(relative);
    summary.max_relative = std::max(summary.max_relative, std::abs(relative));
    summary.min_signed_relative = std::min(summary.min_signed_relative, relative);
    ++counted;
  }
  summary.mean_relative /= counted;
  return summary;
}

double great_circle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0));
}
double straight_line(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a - b).norm();
}

}  // namespace

TEST_CASE("heat method matches great-circle distances on a sphere", "[geodesics]") {
  const Mesh sphere = icosphere(4);  // 2562 vertices
  const ErrorSummary e = compare(sphere, GeodesicBackend::heat, 0, great_circle, 0.3);
  INFO("mean " << e.mean_relative << " max " << e.max_relative);
  // Measured: mean 0.9%, max 2.8%.
  CHECK(e.mean_relative < 0.02);
  CHECK(e.max_relative < 0.06);
}

TEST_CASE("Dijkstra matches great-circle distances on a sphere within its known bias",
          "[geodesics]") {
  const Mesh sphere = icosphere(4);
  const ErrorSummary e = compare(sphere, GeodesicBackend::dijkstra, 0, great_circle, 0.3);
  INFO("mean " << e.mean_relative << " max " << e.max_relative);
  // Measured: mean 8.2%, max 19.6% (zig-zag paths along edges).
  CHECK(e.mean_relative < 0.12);
  CHECK(e.max_relative < 0.25);
  CHECK(e.mean_relative > 0.001);  // edge paths are not geodesics: a zero error is a bug
}

TEST_CASE("both backends match straight lines on a flat disc", "[geodesics]") {
  const Mesh disc = flat_disc(1.0, 30);
  for (GeodesicBackend backend : {GeodesicBackend::heat, GeodesicBackend::dijkstra}) {
    const ErrorSummary e = compare(disc, backend, 0, straight_line, 0.2);
    INFO(to_string(backend) << ": mean " << e.mean_relative << " max " << e.max_relative);
    if (backend == GeodesicBackend::heat) {
      CHECK(e.mean_relative < 0.015);  // measured: mean 0.6%, max 2.0%
      CHECK(e.max_relative < 0.05);
    } else {
      CHECK(e.min_signed_relative >= -1e-12);  // an edge path is never shorter than a line
      CHECK(e.mean_relative < 0.12);           // measured: mean 7.9%, max 12%
    }
  }
}

TEST_CASE("distances scale with the mesh", "[geodesics]") {
  const Mesh sphere = icosphere(3);
  for (GeodesicBackend backend : {GeodesicBackend::heat, GeodesicBackend::dijkstra}) {
    const auto unit = make_geodesic_solver(sphere, backend)->distances_from(5);
    const auto big = make_geodesic_solver(scaled(sphere, 3.0), backend)->distances_from(5);
    for (int v = 0; v < sphere.vertex_count(); v += 37) CHECK(big[v] == Approx(3 * unit[v]));
  }
}
