// Geodesic backends against analytic distances: great circles on the unit sphere,
// straight lines on a flat disc, unrolled lines on an open cylinder; the heat solver
// against CGAL's own Heat_method_3 run on the same mesh.
#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "geodesics.hpp"
#include "heat_operators.hpp"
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

namespace {

// Open cylinder of radius 1 and height 2 around the z axis: `around` x `along` vertices.
Mesh open_cylinder(int around, int along) {
  Mesh mesh;
  for (int row = 0; row < along; ++row)
    for (int col = 0; col < around; ++col) {
      const double angle = 2 * std::numbers::pi * col / around;
      mesh.positions.emplace_back(std::cos(angle), std::sin(angle), 2.0 * row / (along - 1));
    }
  const auto id = [&](int row, int col) { return row * around + col % around; };
  for (int row = 0; row + 1 < along; ++row)
    for (int col = 0; col < around; ++col) {
      mesh.triangles.push_back({id(row, col), id(row, col + 1), id(row + 1, col + 1)});
      mesh.triangles.push_back({id(row, col), id(row + 1, col + 1), id(row + 1, col)});
    }
  return mesh;
}

// Geodesic on the unit cylinder: the straight line on the unrolled surface.
double unrolled_line(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  double angle = std::abs(std::atan2(a.y(), a.x()) - std::atan2(b.y(), b.x()));
  angle = std::min(angle, 2 * std::numbers::pi - angle);
  return std::hypot(angle, a.z() - b.z());
}

// Distances from `source` by CGAL's Heat_method_3 on the intrinsic Delaunay triangulation.
std::vector<double> cgal_heat_distances(const Mesh& mesh, int source) {
  using Kernel = CGAL::Simple_cartesian<double>;
  using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
  using VertexIndex = SurfaceMesh::Vertex_index;
  SurfaceMesh surface;
  for (const auto& p : mesh.positions) surface.add_vertex(Kernel::Point_3(p.x(), p.y(), p.z()));
  for (const auto& t : mesh.triangles)
    surface.add_face(VertexIndex(t[0]), VertexIndex(t[1]), VertexIndex(t[2]));
  auto distance = surface.add_property_map<VertexIndex, double>("v:distance", 0).first;
  CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<SurfaceMesh,
                                                         CGAL::Heat_method_3::Intrinsic_Delaunay>
      method(surface);
  method.add_source(VertexIndex(source));
  method.estimate_geodesic_distances(distance);
  std::vector<double> result;
  for (VertexIndex v : surface.vertices()) result.push_back(std::max(0.0, distance[v]));
  return result;
}

}  // namespace

TEST_CASE("heat method matches unrolled lines on a cylinder", "[geodesics]") {
  const Mesh cylinder = open_cylinder(64, 41);
  const int source = 20 * 64;  // middle row
  const ErrorSummary e = compare(cylinder, GeodesicBackend::heat, source, unrolled_line, 0.3);
  INFO("mean " << e.mean_relative << " max " << e.max_relative);
  CHECK(e.mean_relative < 0.02);
  CHECK(e.max_relative < 0.08);
}

TEST_CASE("heat solver gives CGAL's Heat_method_3 distances up to round-off", "[geodesics]") {
  // A stretched sphere (many intrinsic flips), a disc (a border) and a cylinder.
  Mesh ellipsoid = icosphere(3);
  for (auto& p : ellipsoid.positions) p.x() *= 2.5;
  const std::vector<Mesh> meshes{ellipsoid, flat_disc(1.0, 12), open_cylinder(24, 13)};
  for (const Mesh& mesh : meshes) {
    const auto solver = make_geodesic_solver(mesh, GeodesicBackend::heat);
    for (int source : {0, mesh.vertex_count() / 3, mesh.vertex_count() - 1}) {
      const std::vector<double> ours = solver->distances_from(source);
      const std::vector<double> cgal = cgal_heat_distances(mesh, source);
      double largest = 0, worst = 0;
      for (int v = 0; v < mesh.vertex_count(); ++v) {
        largest = std::max(largest, cgal[v]);
        worst = std::max(worst, std::abs(ours[v] - cgal[v]));
      }
      INFO("vertices " << mesh.vertex_count() << " source " << source << " worst " << worst);
      CHECK(worst <= 1e-9 * largest);
    }
  }
}

TEST_CASE("distances from many sources at once equal one source at a time", "[geodesics]") {
  const Mesh sphere = icosphere(3);
  for (GeodesicBackend backend : {GeodesicBackend::heat, GeodesicBackend::dijkstra}) {
    const auto solver = make_geodesic_solver(sphere, backend);
    const std::vector<int> sources{3, 100, 7, 600, 3};
    const auto fields = solver->distances_from_each(sources);
    REQUIRE(fields.size() == sources.size());
    for (std::size_t s = 0; s < sources.size(); ++s)
      CHECK(fields[s] == solver->distances_from(sources[s]));
  }
}

TEST_CASE(
    "heat operators: a symmetric Laplacian that annihilates constants, lumped mass "
    "summing to the area",
    "[geodesics]") {
  // The unit sphere, brought to unit size by a power of two: radius 1/4.
  const Mesh sphere = icosphere(4);
  const HeatOperators operators = heat_method_operators(sphere);
  const Eigen::SparseMatrix<double>& laplacian = operators.laplacian;
  REQUIRE(laplacian.rows() == sphere.vertex_count());
  const Eigen::SparseMatrix<double> transposed = laplacian.transpose();
  CHECK((laplacian - transposed).norm() <= 1e-12 * laplacian.norm());
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(sphere.vertex_count());
  // L_c 1 = 0 up to the 1e-8 the solver adds at every corner: 3 F of them in all (the
  // intrinsic flips change which vertex gets how many, not the face count).
  const Eigen::VectorXd row_sums = laplacian * ones;
  CHECK(row_sums.minCoeff() > 0);
  CHECK(std::abs(row_sums.sum() - 3e-8 * sphere.face_count()) <= 1e-12);
  // (M + t L_c) 1 = M 1 up to t times those: the lumped masses, which sum to the area.
  const double area = (operators.heat * ones).sum();
  const double sphere_area = 4 * std::numbers::pi / 16;
  CHECK(std::abs(area - sphere_area) <= 0.01 * sphere_area);
  CHECK(area < sphere_area);  // inscribed triangles
}
