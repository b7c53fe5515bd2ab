// Which way faces point, against analytic truth (a sphere, a hemisphere shell) and against
// the synthetic range scans, whose faces are those of the outward posed body.
#include <catch2/catch.hpp>
#include <cmath>

#include "class_model.hpp"
#include "creature_catalog.hpp"
#include "outward_orientation.hpp"
#include "primitive_meshes.hpp"
#include "range_scan.hpp"

using namespace isopart;

namespace {

Mesh flipped(Mesh mesh) {
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  return mesh;
}

// The faces of `mesh` whose centroid satisfies `keep`, vertices unchanged (unused ones are
// harmless: they have no normal and no faces).
template <typename Keep>
Mesh faces_where(const Mesh& mesh, Keep keep) {
  Mesh piece = mesh;
  piece.triangles.clear();
  for (const auto& t : mesh.triangles)
    if (keep((mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3))
      piece.triangles.push_back(t);
  return piece;
}

// Mean of n . p / |p| over faces: +1 for a sphere about the origin with outward faces.
double mean_radial_alignment(const Mesh& mesh) {
  double sum = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.positions[t[0]];
    const Eigen::Vector3d n = (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a);
    sum += n.normalized().dot(((a + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3).normalized());
  }
  return sum / mesh.face_count();
}

// A torus about the z axis (major radius R, minor r), wound outward.
Mesh torus(double major, double minor, int rings, int sides) {
  Mesh mesh;
  const double tau = 2 * std::acos(-1.0);
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < sides; ++j) {
      const double u = tau * i / rings, v = tau * j / sides;
      mesh.positions.emplace_back((major + minor * std::cos(v)) * std::cos(u),
                                  (major + minor * std::cos(v)) * std::sin(u), minor * std::sin(v));
    }
  const auto id = [&](int i, int j) { return (i % rings) * sides + (j % sides); };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < sides; ++j) {
      mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      mesh.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return mesh;
}

}  // namespace

TEST_CASE("outward orientation: a closed sphere by its volume", "[orientation]") {
  const Mesh sphere = icosphere(3);
  REQUIRE(mean_radial_alignment(sphere) > 0.99);  // the primitive is wound outward
  CHECK_FALSE(faces_point_inward(sphere));
  CHECK(faces_point_inward(flipped(sphere)));
  Mesh reoriented = flipped(sphere);
  CHECK(orient_outward(reoriented));
  CHECK(mean_radial_alignment(reoriented) > 0.99);
  CHECK_FALSE(orient_outward(reoriented));
}

TEST_CASE("outward orientation: open shells by local convexity", "[orientation]") {
  const Mesh sphere = icosphere(4);
  // A cap seen from above, and a thin band about the equator whose centroid is at the
  // sphere's centre (the cone sum of a band is nearly zero either way).
  const Mesh cap = faces_where(sphere, [](const Eigen::Vector3d& c) { return c.z() > 0.3; });
  const Mesh band =
      faces_where(sphere, [](const Eigen::Vector3d& c) { return std::abs(c.z()) < 0.15; });
  // The inner side of half a ring, as a camera at the ring's centre sees a curled body:
  // locally convex across the tube, while its centroid lies on the side its normals face.
  const Mesh ring = torus(1, 0.2, 96, 32);
  const Mesh inner_arc = faces_where(
      ring, [](const Eigen::Vector3d& c) { return c.y() > 0 && std::hypot(c.x(), c.y()) < 1; });
  for (const Mesh* shell : {&cap, &band, &inner_arc}) {
    CHECK_FALSE(faces_point_inward(*shell));
    CHECK(faces_point_inward(flipped(*shell)));
  }
}

TEST_CASE("outward orientation: single-view range scans of a body point outward",
          "[orientation][synth]") {
  synth::SymmetricMeshingParams params;
  params.target_vertices = 2000;
  const synth::ClassModel model = synth::build_class_model(synth::creature_class("human"), params);
  const Mesh posed = synth::class_pose(model, 4, 0).mesh;
  synth::DeterministicRandom random(11);
  synth::RangeScanOptions options;
  options.remesh_probability = 0;  // the scan keeps the posed body's own (outward) faces
  int inward = 0, flipped_seen_outward = 0;
  constexpr int views = 16;
  for (int view = 0; view < views; ++view) {
    const Mesh scan = synth::make_range_scan(posed, random, options).scan.mesh;
    inward += faces_point_inward(scan);
    flipped_seen_outward += !faces_point_inward(flipped(scan));
  }
  CHECK(inward == 0);
  CHECK(flipped_seen_outward == 0);
}
