// Ray casting against an AABB tree of the posed triangles, connected pieces by
// breadth-first search, then the finishing steps the plane cuts share.
#include "range_scan.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <queue>
#include <stdexcept>

#include "mesh_adjacency.hpp"
#include "surface_mesh_conversion.hpp"

namespace isopart::synth {

namespace {

using Triangles = std::vector<Kernel::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Kernel::Point_3 point_of(const Eigen::Vector3d& p) {
  return {p.x(), p.y(), p.z()};
}

// Uniform over the area of the band of the unit sphere between two elevations (y up):
// the height y = sin(elevation) is uniform there (Archimedes).
Eigen::Vector3d uniform_direction(DeterministicRandom& random, double min_elevation_degrees,
                                  double max_elevation_degrees) {
  const double degree = std::numbers::pi / 180;
  const double y = random.uniform(std::sin(min_elevation_degrees * degree),
                                  std::sin(max_elevation_degrees * degree));
  const double phi = random.uniform(0, 2 * std::numbers::pi);
  const double r = std::sqrt(std::max(0.0, 1 - y * y));
  return {r * std::cos(phi), y, r * std::sin(phi)};
}

// Box-Muller.
double standard_normal(DeterministicRandom& random) {
  const double u = 1 - random.uniform();  // in (0, 1]
  const double v = random.uniform();
  return std::sqrt(-2 * std::log(u)) * std::cos(2 * std::numbers::pi * v);
}

}  // namespace

std::vector<bool> visible_faces(const Mesh& mesh, const Eigen::Vector3d& viewpoint,
                                double min_incidence_cosine) {
  Triangles triangles;
  triangles.reserve(mesh.face_count());
  for (const auto& t : mesh.triangles)
    triangles.emplace_back(point_of(mesh.positions[t[0]]), point_of(mesh.positions[t[1]]),
                           point_of(mesh.positions[t[2]]));
  const Tree tree(triangles.begin(), triangles.end());
  const double box_diagonal = [&] {
    const auto box = bounding_box(mesh);
    return (box[1] - box[0]).norm();
  }();
  const double tolerance = 1e-7 * box_diagonal;

  std::vector<bool> visible(mesh.face_count(), false);
  for (int f = 0; f < mesh.face_count(); ++f) {
    const auto& t = mesh.triangles[f];
    const Eigen::Vector3d& a = mesh.positions[t[0]];
    const Eigen::Vector3d normal = (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a);
    const Eigen::Vector3d centroid = (a + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.0;
    const Eigen::Vector3d to_camera = viewpoint - centroid;
    const double distance = to_camera.norm();
    if (normal.norm() == 0 ||
        to_camera.dot(normal) <= min_incidence_cosine * distance * normal.norm())
      continue;  // back-facing or grazing
    const Kernel::Ray_3 ray(point_of(viewpoint), point_of(centroid));
    const auto hit = tree.first_intersection(ray);
    if (!hit) continue;
    if (static_cast<int>(hit->second - triangles.begin()) == f) {
      visible[f] = true;
      continue;
    }
    // Another face hit first: visible only if it is no nearer (a shared edge or vertex).
    const auto* point = boost::get<Kernel::Point_3>(&hit->first);
    if (point == nullptr) continue;  // the ray runs along a face: call it occluded
    const double hit_distance = std::sqrt(CGAL::squared_distance(*point, point_of(viewpoint)));
    visible[f] = hit_distance >= distance - tolerance;
  }
  return visible;
}

std::vector<bool> largest_piece(const Mesh& mesh, const MeshAdjacency& adjacency,
                                const std::vector<bool>& selected) {
  std::vector<int> piece(mesh.face_count(), -1);
  std::vector<double> piece_area;
  for (int start = 0; start < mesh.face_count(); ++start) {
    if (!selected[start] || piece[start] >= 0) continue;
    const int label = static_cast<int>(piece_area.size());
    std::vector<bool> faces(mesh.face_count(), false);
    std::queue<int> queue;
    queue.push(start);
    piece[start] = label;
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop();
      faces[f] = true;
      for (const int g : adjacency.across[f])
        if (g >= 0 && selected[g] && piece[g] < 0) {
          piece[g] = label;
          queue.push(g);
        }
    }
    piece_area.push_back(selected_area(mesh, faces));
  }
  if (piece_area.empty()) return std::vector<bool>(mesh.face_count(), false);
  const int largest =
      static_cast<int>(std::max_element(piece_area.begin(), piece_area.end()) - piece_area.begin());
  std::vector<bool> kept(mesh.face_count(), false);
  int anchor = -1;
  for (int f = 0; f < mesh.face_count(); ++f)
    if (piece[f] == largest) {
      kept[f] = true;
      if (anchor < 0) anchor = mesh.triangles[f][0];
    }
  return manifold_piece(mesh, adjacency, std::move(kept), anchor);
}

RangeScan make_range_scan(const Mesh& posed, DeterministicRandom& random,
                          const RangeScanOptions& options) {
  const auto box = bounding_box(posed);
  const Eigen::Vector3d center = 0.5 * (box[0] + box[1]);
  const double radius = 0.5 * (box[1] - box[0]).norm();
  const double complete_area = surface_area(posed);
  const MeshAdjacency adjacency = mesh_adjacency(posed);

  constexpr int attempts = 200;
  RangeScan result;
  std::vector<bool> kept;
  for (int attempt = 0; attempt < attempts && kept.empty(); ++attempt) {
    const Eigen::Vector3d viewpoint =
        center +
        random.uniform(options.min_distance, options.max_distance) * radius *
            uniform_direction(random, options.min_elevation_degrees, options.max_elevation_degrees);
    std::vector<bool> piece = largest_piece(
        posed, adjacency, visible_faces(posed, viewpoint, options.min_incidence_cosine));
    if (selected_area(posed, piece) >= options.min_area_fraction * complete_area) {
      kept = std::move(piece);
      result.viewpoint = viewpoint;
    }
  }
  if (kept.empty())
    throw std::runtime_error(
        fmt::format("range scan: no viewpoint in {} shows {:.0f}% of the surface as one piece",
                    attempts, 100 * options.min_area_fraction));

  PartialScan& scan = result.scan;
  const Eigen::Vector3d& v = result.viewpoint;
  scan.cut = fmt::format("range scan from ({:.2f}, {:.2f}, {:.2f})", v.x(), v.y(), v.z());
  Submesh piece = extract_submesh(posed, kept);
  scan.area_fraction = surface_area(piece.mesh) / complete_area;
  if (random.chance(options.remesh_probability)) {
    piece = remeshed(piece, random);
    scan.remeshed = true;
  }
  const double sigma = options.depth_noise * 2 * radius;
  if (sigma > 0)
    for (auto& p : piece.mesh.positions)
      p += sigma * standard_normal(random) * (p - v).normalized();
  piece = shuffled(piece, random);
  scan.scale = random_scale(random, options.min_scale, options.max_scale);
  scan.mesh = scaled(piece.mesh, scan.scale);
  scan.ground_truth = std::move(piece.original_vertex);
  return result;
}

}  // namespace isopart::synth
