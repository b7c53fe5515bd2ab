// Closing a boundary's notches, against a flat grid with a slit cut into it (the distance
// across the slit's mouth is known) and against boundaries that have no notch.
#include <algorithm>
#include <catch2/catch.hpp>
#include <map>
#include <utility>

#include "boundary_notches.hpp"
#include "geodesics.hpp"
#include "pair_matching.hpp"
#include "primitive_meshes.hpp"
#include "scan_boundary.hpp"
#include "shape_descriptor.hpp"

using namespace isopart;

namespace {

constexpr int grid_cells = 40;  // per side of the unit square

int grid_vertex(int i, int j) {
  return j * (grid_cells + 1) + i;
}

// The unit square in z = 0, each cell split into two triangles, without the cells whose
// lower left corner (i, j) `removed` accepts.
template <typename Removed>
Mesh flat_grid(Removed removed) {
  Mesh mesh;
  const double h = 1.0 / grid_cells;
  for (int j = 0; j <= grid_cells; ++j)
    for (int i = 0; i <= grid_cells; ++i) mesh.positions.emplace_back(i * h, j * h, 0);
  for (int j = 0; j < grid_cells; ++j)
    for (int i = 0; i < grid_cells; ++i) {
      if (removed(i, j)) continue;
      mesh.triangles.push_back(
          {grid_vertex(i, j), grid_vertex(i + 1, j), grid_vertex(i + 1, j + 1)});
      mesh.triangles.push_back(
          {grid_vertex(i, j), grid_vertex(i + 1, j + 1), grid_vertex(i, j + 1)});
    }
  return mesh;
}

// A slit one cell wide from the lower edge to half the height, at x = 0.5.
bool slit(int i, int j) {
  return i == grid_cells / 2 && j < grid_cells / 2;
}

// Every edge has at most one face on each side, and no face repeats an edge's direction.
bool consistently_oriented_manifold(const Mesh& mesh) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (++directed[{t[k], t[(k + 1) % 3]}] > 1) return false;
  return true;
}

}  // namespace

TEST_CASE("closing a slit's notch gives the path across its mouth back", "[notches]") {
  const Mesh cut = flat_grid(slit);
  const ClosedNotches closed = close_boundary_notches(cut);
  REQUIRE(closed.ears_added > 0);
  CHECK(closed.mesh.positions == cut.positions);
  CHECK(closed.mesh.vertex_count() == cut.vertex_count());
  CHECK(consistently_oriented_manifold(closed.mesh));

  // From (0.3, 0.2) to (0.8, 0.2): 0.5 straight across the slit; round its end at
  // (0.5..0.525, 0.5) about 0.74.
  const int a = grid_vertex(12, 8), b = grid_vertex(32, 8);
  const auto before = make_geodesic_solver(cut, GeodesicBackend::heat)->distances_from(a)[b];
  const auto after = make_geodesic_solver(closed.mesh, GeodesicBackend::heat)->distances_from(a)[b];
  CHECK(before > 0.70);
  CHECK(after == Approx(0.5).epsilon(0.05));

  // The slit is closed up to its mouth: no boundary vertex is left inside the square.
  for (const int v : boundary_vertices(closed.mesh)) {
    const Eigen::Vector3d& p = closed.mesh.positions[v];
    const bool on_square_edge =
        p.x() < 1e-9 || p.y() < 1e-9 || p.x() > 1 - 1e-9 || p.y() > 1 - 1e-9;
    CHECK(on_square_edge);
  }
}

TEST_CASE(
    "a straight cut, a round rim and a closed mesh have no notch; a wide opening keeps its width",
    "[notches]") {
  SECTION("the square's straight edges") {
    CHECK(close_boundary_notches(flat_grid([](int, int) { return false; })).ears_added == 0);
  }
  SECTION("a disc's round rim") {
    CHECK(close_boundary_notches(flat_disc(1.0, 12)).ears_added == 0);
  }
  SECTION("a notch wider than the longest new edge keeps its width") {
    // Ten cells wide: its inner corners are cut off by a few ears, its floor stays open.
    const auto wide = [](int i, int j) { return i >= 15 && i < 25 && j < grid_cells / 2; };
    const ClosedNotches closed = close_boundary_notches(flat_grid(wide));
    CHECK(closed.ears_added > 0);
    CHECK(closed.ears_added <= 12);
    const std::vector<int> boundary = boundary_vertices(closed.mesh);
    CHECK(std::binary_search(boundary.begin(), boundary.end(), grid_vertex(20, grid_cells / 2)));
  }
  SECTION("a sphere") {
    const Mesh sphere = icosphere(2);
    const ClosedNotches closed = close_boundary_notches(sphere);
    CHECK(closed.ears_added == 0);
    CHECK(closed.mesh.triangles == sphere.triangles);
  }
}

namespace {

// The largest ratio of a descriptor's geodesic to the straight distance, over its samples'
// pairs at least 0.1 apart.
double largest_detour(const Mesh& mesh, const ShapeDescriptor& shape) {
  double largest = 0;
  for (int i = 0; i < shape.samples.size(); ++i)
    for (int j = 0; j < shape.samples.size(); ++j) {
      const double chord =
          (mesh.positions[shape.samples.vertices[i]] - mesh.positions[shape.samples.vertices[j]])
              .norm();
      if (chord >= 0.1) largest = std::max(largest, shape.samples.geodesics(i, j) / chord);
    }
  return largest;
}

}  // namespace

TEST_CASE("a pair match's descriptor measures paths with the notches closed; a store's does not",
          "[notches]") {
  // On the flat square every geodesic is the straight distance; with the slit open, a
  // path between samples on either side of it runs round its end.
  const Mesh cut = flat_grid(slit);
  DescriptorParams closing;
  closing.close_notches = true;
  const ShapeDescriptor closed = describe_shape(cut, closing);
  const ShapeDescriptor open = describe_shape(cut, DescriptorParams{});
  CHECK(largest_detour(cut, closed) < 1.1);
  CHECK(largest_detour(cut, open) > 1.3);
  // The faces added are counted for the user (InputChanges::notch_faces).
  CHECK(closed.measured_notch_faces == close_boundary_notches(cut).ears_added);
  CHECK(closed.measured_notch_faces > 0);
  CHECK(open.measured_notch_faces == 0);
  PairMatchOptions pair;
  CHECK(pair.closes_notches());
  pair.match.paper = true;
  CHECK_FALSE(pair.closes_notches());
}
