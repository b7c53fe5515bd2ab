// The rigid fit against analytic truth: a cropped copy of a shape moved, turned and scaled
// fits it to round-off with the scale it was given; its mirror image and a copy with one
// part bent do not fit; the surface points cover the surface as farthest-point sampling
// guarantees.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "mesh.hpp"
#include "primitive_meshes.hpp"
#include "rigid_fit.hpp"
#include "surface_points.hpp"

using namespace isopart;

namespace {

// An icosphere bent into a shape with no symmetry: a bulge on one side, stretched along z,
// sheared in x by y².
Mesh lumpy_shape() {
  Mesh mesh = icosphere(3);
  for (Eigen::Vector3d& p : mesh.positions) {
    const double bulge = 0.8 * std::exp(-3 * (p - Eigen::Vector3d(0.6, 0.5, 0.4)).squaredNorm());
    p *= 1 + bulge;
    p = Eigen::Vector3d(p.x() + 0.3 * p.y() * p.y(), p.y(), 1.6 * p.z() + 0.2 * p.x());
  }
  return mesh;
}

// The mesh's vertices moved by `move` (positions only; the triangles kept, reversed when
// `move` reflects, so that normals stay outward).
Mesh moved(const Mesh& mesh, const Eigen::Affine3d& move) {
  Mesh out = mesh;
  for (Eigen::Vector3d& p : out.positions) p = move * p;
  if (move.linear().determinant() < 0)
    for (auto& t : out.triangles) std::swap(t[1], t[2]);
  return out;
}

// The triangles whose three vertices satisfy `keep`, and the vertices they use; file ids
// are the uncut mesh's vertex numbers.
template <class Keep>
Mesh cropped(const Mesh& mesh, Keep keep) {
  std::vector<int> used(mesh.positions.size(), -1);
  Mesh compact;
  for (auto t : mesh.triangles) {
    if (!keep(mesh.positions[t[0]]) || !keep(mesh.positions[t[1]]) || !keep(mesh.positions[t[2]]))
      continue;
    for (int& v : t) {
      if (used[v] < 0) {
        used[v] = compact.vertex_count();
        compact.positions.push_back(mesh.positions[v]);
        compact.file_vertex_ids.push_back(v);
      }
      v = used[v];
    }
    compact.triangles.push_back(t);
  }
  return compact;
}

// What rigid_fit reads of a shape: every 9th vertex as a sample, every vertex as a surface
// point (so that a piece of the shape has each of its points among the shape's), the area.
ShapeDescriptor fit_descriptor(const Mesh& mesh) {
  ShapeDescriptor shape;
  for (int v = 0; v < mesh.vertex_count(); v += 9) {
    shape.sample_positions.push_back(mesh.positions[v]);
    shape.sample_file_vertex_ids.push_back(mesh.file_vertex_id(v));
  }
  shape.surface = surface_points(mesh, vertex_normals(mesh), mesh.vertex_count());
  shape.area = surface_area(mesh);
  return shape;
}

// Pairs of samples standing for the same vertex of the uncut shape, through `vertex_of`
// (scan file vertex -> target file vertex).
template <class VertexOf>
std::vector<std::pair<int, int>> pairs_by_vertex(const ShapeDescriptor& scan,
                                                 const ShapeDescriptor& target,
                                                 VertexOf vertex_of) {
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < scan.sample_file_vertex_ids.size(); ++i)
    for (std::size_t j = 0; j < target.sample_file_vertex_ids.size(); ++j)
      if (vertex_of(scan.sample_file_vertex_ids[i]) == target.sample_file_vertex_ids[j])
        pairs.emplace_back(static_cast<int>(i), static_cast<int>(j));
  return pairs;
}

Eigen::Affine3d similarity(double scale, const Eigen::Vector3d& axis, double angle,
                           const Eigen::Vector3d& shift) {
  return Eigen::Translation3d(shift) * Eigen::AngleAxisd(angle, axis.normalized()) *
         Eigen::Scaling(scale);
}

}  // namespace

TEST_CASE("a moved, turned and scaled crop of a shape fits it rigidly, at its scale") {
  const Mesh shape = lumpy_shape();
  const ShapeDescriptor target = fit_descriptor(shape);
  const Mesh scan_mesh = moved(shape, similarity(0.37, {1, 2, 3}, 2.1, {5, -4, 7}));
  // Half of it: the side of the moved shape's first vertex.
  const Eigen::Vector3d cut_at = scan_mesh.positions[0];
  const Mesh half = cropped(
      scan_mesh, [&](const Eigen::Vector3d& p) { return (p - cut_at).norm() < 0.37 * 1.8; });
  REQUIRE(half.vertex_count() > 100);
  REQUIRE(half.vertex_count() < scan_mesh.vertex_count() * 0.8);
  // The crop keeps file ids of the moved copy, which are the shape's vertex numbers.
  const ShapeDescriptor scan = fit_descriptor(half);
  const auto pairs = pairs_by_vertex(scan, target, [](int v) { return v; });
  REQUIRE(pairs.size() >= 4);
  const auto fit = rigid_fit(scan, target, pairs);
  REQUIRE(fit);
  CHECK(fit->residual < 1e-9);
  CHECK(fit->scale == Approx(1 / 0.37).epsilon(1e-9));
}

TEST_CASE("the pairs' own fit: exact pairs of a moved copy fit to round-off, shuffled ones not") {
  const Mesh shape = lumpy_shape();
  const ShapeDescriptor target = fit_descriptor(shape);
  const ShapeDescriptor scan =
      fit_descriptor(moved(shape, similarity(2.5, {0, 1, 1}, 0.8, {1, 1, 1})));
  auto pairs = pairs_by_vertex(scan, target, [](int v) { return v; });
  REQUIRE(pairs.size() > 20);
  const auto exact = pair_fit_residual(scan, target, pairs);
  REQUIRE(exact);
  CHECK(*exact < 1e-9);
  // Each scan sample paired with the target sample of the next one: no similarity fits.
  for (std::size_t k = 0; k < pairs.size(); ++k)
    pairs[k].second = pairs[(k + 1) % pairs.size()].second;
  const auto shuffled = pair_fit_residual(scan, target, pairs);
  REQUIRE(shuffled);
  CHECK(*shuffled > 0.05);
  CHECK_FALSE(pair_fit_residual(scan, target, {{0, 0}, {1, 1}, {2, 2}}));
}

TEST_CASE("a mirror image and a shape with a bent part do not fit rigidly") {
  const Mesh shape = lumpy_shape();
  const ShapeDescriptor target = fit_descriptor(shape);
  SECTION("mirror image, each sample paired with its own vertex") {
    Eigen::Affine3d mirror = Eigen::Affine3d::Identity();
    mirror.linear()(0, 0) = -1;
    const ShapeDescriptor scan = fit_descriptor(moved(shape, mirror));
    const auto fit =
        rigid_fit(scan, target, pairs_by_vertex(scan, target, [](int v) { return v; }));
    REQUIRE(fit);
    CHECK(fit->residual > 2 * rigid_fit_threshold);
  }
  SECTION("the part above z = 0.4 (about a third) turned by 40 degrees about a horizontal axis") {
    Mesh bent = shape;
    const Eigen::AngleAxisd turn(0.7, Eigen::Vector3d::UnitX());
    for (Eigen::Vector3d& p : bent.positions)
      if (p.z() > 0.4) p = Eigen::Vector3d(0, 0, 0.4) + turn * (p - Eigen::Vector3d(0, 0, 0.4));
    const ShapeDescriptor scan = fit_descriptor(bent);
    const auto fit =
        rigid_fit(scan, target, pairs_by_vertex(scan, target, [](int v) { return v; }));
    REQUIRE(fit);
    CHECK(fit->residual > rigid_fit_threshold);
  }
  SECTION("a fit the closest-point rounds shrink onto a patch: no fit") {
    RigidFitParams strict;
    strict.largest_scale_change = 1.0000001;  // the pairs below start 10 % off in scale
    const Mesh small = moved(shape, similarity(1.1, {0, 0, 1}, 0, {0, 0, 0}));
    const ShapeDescriptor scan = fit_descriptor(small);
    const auto pairs = pairs_by_vertex(scan, target, [](int v) { return v; });
    ShapeDescriptor off_scale = scan;
    for (Eigen::Vector3d& p : off_scale.sample_positions) p *= 1.1;  // pairs say 1 / 1.21
    CHECK(rigid_fit(scan, target, pairs, strict));
    CHECK_FALSE(rigid_fit(off_scale, target, pairs, strict));
  }
  SECTION("no surface points, or fewer than 4 pairs: not measured") {
    ShapeDescriptor bare = target;
    bare.surface = {};
    CHECK_FALSE(rigid_fit(bare, target, {{0, 0}, {1, 1}, {2, 2}, {3, 3}}));
    CHECK_FALSE(rigid_fit(target, target, {{0, 0}, {1, 1}, {2, 2}}));
    CHECK(rigid_fit(target, target, {{0, 0}, {1, 1}, {2, 2}, {3, 3}}));
  }
}

TEST_CASE("surface points are distinct vertices that cover the surface within their spacing") {
  const Mesh shape = lumpy_shape();
  const SurfacePoints points = surface_points(shape, vertex_normals(shape), 200);
  REQUIRE(points.size() == 200);
  REQUIRE(points.normals.size() == 200);
  double spacing = std::numeric_limits<double>::infinity();
  for (int a = 0; a < points.size(); ++a)
    for (int b = a + 1; b < points.size(); ++b)
      spacing = std::min(spacing, (points.positions[a] - points.positions[b]).norm());
  REQUIRE(spacing > 0);
  // Farthest-point sampling: no vertex lies farther from the points than the closest two
  // points lie from each other.
  double cover = 0;
  for (const Eigen::Vector3d& p : shape.positions) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& q : points.positions) nearest = std::min(nearest, (p - q).norm());
    cover = std::max(cover, nearest);
  }
  CHECK(cover <= spacing + 1e-12);
  for (const Eigen::Vector3d& n : points.normals) CHECK(n.norm() == Approx(1));
  CHECK(surface_points(shape, vertex_normals(shape), 100000).size() == shape.vertex_count());
}
