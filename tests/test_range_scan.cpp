// Single-view range scans: the visible cap of a sphere against its analytic area, the
// hole an occluder casts, ground truth and depth noise on a posed creature, determinism,
// and the manifest's scan kind.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "class_model.hpp"
#include "collection_manifest.hpp"
#include "creature_catalog.hpp"
#include "face_selection.hpp"
#include "mesh_adjacency.hpp"
#include "partial_remesh.hpp"
#include "primitive_meshes.hpp"
#include "range_scan.hpp"
#include "surface_mesh_conversion.hpp"

using namespace isopart;
using namespace isopart::synth;

namespace {

Mesh translated(Mesh mesh, double scale, const Eigen::Vector3d& offset) {
  for (auto& p : mesh.positions) p = scale * p + offset;
  return mesh;
}

Mesh joined(const Mesh& a, const Mesh& b) {
  Mesh mesh = a;
  const int offset = a.vertex_count();
  mesh.positions.insert(mesh.positions.end(), b.positions.begin(), b.positions.end());
  for (const auto& t : b.triangles)
    mesh.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return mesh;
}

// V - E + F of the selected faces.
int euler_characteristic(const Mesh& mesh, const std::vector<bool>& selected) {
  const Submesh piece = extract_submesh(mesh, selected);
  const MeshAdjacency adjacency = mesh_adjacency(piece.mesh);
  int border_edges = 0;
  for (const auto& across : adjacency.across)
    for (const int g : across) border_edges += g < 0;
  const int faces = piece.mesh.face_count();
  const int edges = (3 * faces + border_edges) / 2;
  return piece.mesh.vertex_count() - edges + faces;
}

const PosedShape& posed_human() {
  static const PosedShape posed = [] {
    SymmetricMeshingParams params;
    params.target_vertices = 2000;
    const ClassModel model = build_class_model(creature_class("human"), params);
    return class_pose(model, 4, 0);
  }();
  return posed;
}

}  // namespace

TEST_CASE("range scan: a sphere seen from distance d shows (1 - r/d)/2 of its area",
          "[synth][range_scan]") {
  const Mesh sphere = icosphere(4);
  const MeshAdjacency adjacency = mesh_adjacency(sphere);
  const double area = surface_area(sphere);
  for (const double d : {1.5, 3.0, 10.0}) {
    const Eigen::Vector3d viewpoint = d * Eigen::Vector3d(1, 2, 2).normalized();
    const std::vector<bool> piece =
        largest_piece(sphere, adjacency, visible_faces(sphere, viewpoint, 0));
    const double fraction = selected_area(sphere, piece) / area;
    const double expected = (1 - 1 / d) / 2;
    INFO("d = " << d << ": visible " << fraction << ", analytic " << expected);
    CHECK(std::abs(fraction - expected) < 0.005);
    // Every kept face lies in the cap p . e >= r^2 / d (up to the faceting).
    for (int f = 0; f < sphere.face_count(); ++f) {
      if (!piece[f]) continue;
      for (const int v : sphere.triangles[f])
        REQUIRE(sphere.positions[v].dot(viewpoint.normalized()) > 1 / d - 0.06);
    }
    CHECK(euler_characteristic(sphere, piece) == 1);  // one disc
  }
}

TEST_CASE("range scan: an occluder in front cuts a hole in what lies behind it",
          "[synth][range_scan]") {
  // A unit sphere, a ball of radius 0.3 at z = 2 and the camera at z = 6: the ball's
  // shadow cone (half angle asin(0.3 / 4)) meets the sphere in a disc of radius ~0.37.
  const Mesh scene = joined(icosphere(4), translated(icosphere(3), 0.3, {0, 0, 2}));
  const int sphere_faces = icosphere(4).face_count();
  const Eigen::Vector3d viewpoint(0, 0, 6);
  const MeshAdjacency adjacency = mesh_adjacency(scene);
  const std::vector<bool> visible = visible_faces(scene, viewpoint, 0);
  const std::vector<bool> piece = largest_piece(scene, adjacency, visible);
  int shadowed = 0, lit = 0;
  for (int f = 0; f < scene.face_count(); ++f) {
    const auto& t = scene.triangles[f];
    const Eigen::Vector3d c =
        (scene.positions[t[0]] + scene.positions[t[1]] + scene.positions[t[2]]) / 3.0;
    const double off_axis = std::hypot(c.x(), c.y());
    if (f >= sphere_faces) {
      CHECK_FALSE(piece[f]);  // the occluder's own cap is the smaller piece
      continue;
    }
    if (c.z() > 0 && off_axis < 0.3) {
      CHECK_FALSE(visible[f]);
      ++shadowed;
    }
    if (c.z() > 0.3 && off_axis > 0.45) {
      CHECK(piece[f]);
      ++lit;
    }
  }
  CHECK(shadowed > 20);
  CHECK(lit > 200);
  CHECK(euler_characteristic(scene, piece) == 0);  // an annulus: the cap with a hole
}

TEST_CASE("range scan: ground truth maps every scan vertex to its class vertex",
          "[synth][range_scan]") {
  const PosedShape& posed = posed_human();
  const double diagonal = [&] {
    const auto box = bounding_box(posed.mesh);
    return (box[1] - box[0]).norm();
  }();
  RangeScanOptions options;
  for (const double remesh : {0.0, 1.0}) {
    options.remesh_probability = remesh;
    options.depth_noise = 0;
    for (int q = 0; q < 3; ++q) {
      DeterministicRandom random(derive_seed(4, "test range scan", q));
      const RangeScan range = make_range_scan(posed.mesh, random, options);
      const PartialScan& scan = range.scan;
      INFO("scan " << q << ": " << scan.cut << ", kept " << scan.area_fraction << ", scale "
                   << scan.scale << ", remeshed " << scan.remeshed);
      CHECK(scan.remeshed == (remesh == 1.0));
      CHECK(scan.area_fraction >= options.min_area_fraction);
      CHECK(scan.area_fraction < 0.5);  // never more than one side
      CHECK(scan.scale >= 0.3);
      CHECK(scan.scale <= 3.0);
      CHECK_NOTHROW(to_surface_mesh(scan.mesh));
      REQUIRE(scan.ground_truth.size() == scan.mesh.positions.size());
      const double tolerance = scan.remeshed ? 1.5 * mean_edge_length(posed.mesh) : 1e-9;
      double worst = 0;
      for (int v = 0; v < scan.mesh.vertex_count(); ++v) {
        const int truth = scan.ground_truth[v];
        REQUIRE(truth >= 0);
        REQUIRE(truth < posed.mesh.vertex_count());
        worst = std::max(
            worst, (scan.mesh.positions[v] / scan.scale - posed.mesh.positions[truth]).norm());
      }
      CHECK(worst <= tolerance);
      // The camera is outside the shape, at the drawn distance from its centre.
      const auto box = bounding_box(posed.mesh);
      const double distance = (range.viewpoint - 0.5 * (box[0] + box[1])).norm();
      CHECK(distance >= options.min_distance * 0.5 * diagonal - 1e-9);
      CHECK(distance <= options.max_distance * 0.5 * diagonal + 1e-9);
    }
  }
}

TEST_CASE("range scan: depth noise moves vertices along their view rays by about sigma",
          "[synth][range_scan]") {
  const PosedShape& posed = posed_human();
  const auto box = bounding_box(posed.mesh);
  RangeScanOptions options;
  options.remesh_probability = 0;
  options.depth_noise = 0.004;
  const double sigma = options.depth_noise * (box[1] - box[0]).norm();
  DeterministicRandom random(derive_seed(4, "test noisy range scan", 0));
  const RangeScan range = make_range_scan(posed.mesh, random, options);
  double squares = 0, largest_sideways = 0;
  for (int v = 0; v < range.scan.mesh.vertex_count(); ++v) {
    const Eigen::Vector3d truth = posed.mesh.positions[range.scan.ground_truth[v]];
    const Eigen::Vector3d moved = range.scan.mesh.positions[v] / range.scan.scale - truth;
    const Eigen::Vector3d ray = (truth - range.viewpoint).normalized();
    squares += moved.squaredNorm();
    largest_sideways = std::max(largest_sideways, (moved - moved.dot(ray) * ray).norm());
  }
  const double rms = std::sqrt(squares / range.scan.mesh.vertex_count());
  INFO("sigma " << sigma << ", rms displacement " << rms);
  CHECK(rms > 0.85 * sigma);
  CHECK(rms < 1.15 * sigma);
  CHECK(largest_sideways < 1e-9 * (box[1] - box[0]).norm());
}

TEST_CASE("range scan: the same seed gives the same scan", "[synth][range_scan]") {
  const PosedShape& posed = posed_human();
  const RangeScanOptions options;
  DeterministicRandom first(derive_seed(8, "range scan", 1)),
      second(derive_seed(8, "range scan", 1));
  const RangeScan a = make_range_scan(posed.mesh, first, options);
  const RangeScan b = make_range_scan(posed.mesh, second, options);
  CHECK(a.scan.mesh.positions == b.scan.mesh.positions);
  CHECK(a.scan.mesh.triangles == b.scan.mesh.triangles);
  CHECK(a.scan.ground_truth == b.scan.ground_truth);
  CHECK(a.scan.cut == b.scan.cut);
  DeterministicRandom other(derive_seed(8, "range scan", 2));
  CHECK(make_range_scan(posed.mesh, other, options).viewpoint != a.viewpoint);
}

TEST_CASE("manifest: a partial without a scan kind is a plane cut", "[synth][range_scan]") {
  nlohmann::json json = {{"shapes",
                          {{{"file", "p.off"},
                            {"name", "p"},
                            {"label", "cat"},
                            {"kind", "partial"},
                            {"source", "cat0"},
                            {"ground_truth", "p.gt.txt"}}}}};
  CHECK(manifest_from_json(json).shapes[0].scan == "plane_cut");
  json["shapes"][0]["scan"] = "range_scan";
  const Manifest manifest = manifest_from_json(json);
  CHECK(manifest.shapes[0].scan == "range_scan");
  CHECK(to_json(manifest)["shapes"][0]["scan"] == "range_scan");
}
