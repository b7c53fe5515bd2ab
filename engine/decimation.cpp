#include "decimation.hpp"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Edge_length_cost.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <meshoptimizer.h>

#include <algorithm>
#include <numeric>
#include <unordered_map>

#include "mesh_io.hpp"
#include "position_key.hpp"

namespace isopart {

namespace {

// The triangles of `corners` (three per triangle) whose vertex set no other triangle
// shares. A collapse that breaks the link condition leaves a flap of two triangles on the
// same three vertices, hanging off an edge; dropping both closes it.
std::vector<std::array<int, 3>> without_repeated_triangles(const std::vector<unsigned>& corners) {
  const std::size_t count = corners.size() / 3;
  std::vector<std::array<int, 3>> sorted(count);
  for (std::size_t t = 0; t < count; ++t) {
    sorted[t] = {int(corners[3 * t]), int(corners[3 * t + 1]), int(corners[3 * t + 2])};
    std::sort(sorted[t].begin(), sorted[t].end());
  }
  std::vector<std::size_t> order(count);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return sorted[a] != sorted[b] ? sorted[a] < sorted[b] : a < b;
  });
  std::vector<bool> repeated(count, false);
  for (std::size_t i = 1; i < count; ++i)
    if (sorted[order[i]] == sorted[order[i - 1]])
      repeated[order[i]] = repeated[order[i - 1]] = true;
  std::vector<std::array<int, 3>> kept;
  kept.reserve(count);
  for (std::size_t t = 0; t < count; ++t)
    if (!repeated[t])
      kept.push_back({int(corners[3 * t]), int(corners[3 * t + 1]), int(corners[3 * t + 2])});
  return kept;
}

// V - E + F.
int euler_characteristic(const Mesh& mesh) {
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) edges.emplace_back(std::minmax(t[k], t[(k + 1) % 3]));
  std::sort(edges.begin(), edges.end());
  const auto edge_count = std::unique(edges.begin(), edges.end()) - edges.begin();
  return mesh.vertex_count() - static_cast<int>(edge_count) + mesh.face_count();
}

// The kept triangles (input vertex ids) cleaned as a loaded file is, if that leaves the
// same surface, coarser: the same Euler characteristic (a zero-area triangle, as collapses
// on a plane can line three vertices up, is dropped and opens a hole) and nearly all of
// the area (the cleaning keeps the largest component: a pinched-off bubble of a few
// triangles may go, a part may not; border collapses cut the corners of a jagged rim).
std::optional<DecimatedMesh> cleaned(const Mesh& mesh, int mesh_euler_characteristic,
                                     double mesh_area,
                                     const std::vector<std::array<int, 3>>& triangles) {
  // The kept vertices, numbered in their order in `mesh`, as a soup.
  const int n = mesh.vertex_count();
  std::vector<int> point_of(n, -1);
  for (const auto& t : triangles)
    for (int v : t) point_of[v] = 0;
  PolygonSoup soup;
  std::vector<int> vertex_of_point;
  for (int v = 0; v < n; ++v)
    if (point_of[v] == 0) {
      point_of[v] = static_cast<int>(vertex_of_point.size());
      vertex_of_point.push_back(v);
      soup.points.push_back({mesh.positions[v].x(), mesh.positions[v].y(), mesh.positions[v].z()});
    }
  for (const auto& t : triangles) {
    for (int v : t) soup.corners.push_back(point_of[v]);
    soup.face_offsets.push_back(static_cast<int>(soup.corners.size()));
  }
  DecimatedMesh result;
  try {
    result.mesh = mesh_from_soup(soup, "decimated mesh").mesh;
  } catch (const MeshError&) {
    return std::nullopt;
  }
  if (euler_characteristic(result.mesh) != mesh_euler_characteristic ||
      surface_area(result.mesh) < 0.97 * mesh_area)
    return std::nullopt;
  for (int& id : result.mesh.file_vertex_ids) {
    id = vertex_of_point[id];
    result.fine_vertex.push_back(id);
    id = mesh.file_vertex_id(id);
  }
  return result;
}

// meshopt_simplify's collapses onto existing vertices, about `triangle_count` triangles.
std::vector<std::array<int, 3>> meshopt_collapses(const Mesh& mesh, std::size_t triangle_count) {
  std::vector<float> positions(3 * mesh.positions.size());
  for (std::size_t v = 0; v < mesh.positions.size(); ++v)
    for (int c = 0; c < 3; ++c) positions[3 * v + c] = static_cast<float>(mesh.positions[v][c]);
  std::vector<unsigned> corners;
  corners.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles)
    for (int v : t) corners.push_back(static_cast<unsigned>(v));
  // An error bound of 1 (the mesh's extent) leaves the triangle count as the only stop.
  std::vector<unsigned> coarse(corners.size());
  coarse.resize(meshopt_simplify(coarse.data(), corners.data(), corners.size(), positions.data(),
                                 mesh.positions.size(), 3 * sizeof(float),
                                 std::min(3 * triangle_count, corners.size()), 1.0f, 0, nullptr));
  return without_repeated_triangles(coarse);
}

// Keeps an endpoint of the collapsed edge where it is (the one on the border, if only one
// is), so that every vertex left is one of the input's.
struct EndpointPlacement {
  template <typename Profile>
  boost::optional<typename Profile::Point> operator()(const Profile& profile) const {
    const bool v0_on_border = profile.surface_mesh().is_border(profile.v0());
    const bool v1_on_border = profile.surface_mesh().is_border(profile.v1());
    return v1_on_border && !v0_on_border ? profile.p1() : profile.p0();
  }
};

// CGAL's edge collapses (shortest edge first, each checked to keep the surface a manifold
// of the same topology) onto existing vertices, about `triangle_count` triangles: slower
// than meshopt_collapses, and sure.
std::vector<std::array<int, 3>> cgal_collapses(const Mesh& mesh, std::size_t triangle_count) {
  using Point = CGAL::Simple_cartesian<double>::Point_3;
  using SurfaceMesh = CGAL::Surface_mesh<Point>;
  namespace SMS = CGAL::Surface_mesh_simplification;
  SurfaceMesh surface;
  for (const auto& p : mesh.positions) surface.add_vertex(Point(p.x(), p.y(), p.z()));
  for (const auto& t : mesh.triangles)
    surface.add_face(SurfaceMesh::Vertex_index(t[0]), SurfaceMesh::Vertex_index(t[1]),
                     SurfaceMesh::Vertex_index(t[2]));
  // The stop counts edges: about 3/2 per triangle.
  SMS::Count_stop_predicate<SurfaceMesh> stop(3 * triangle_count / 2);
  SMS::edge_collapse(surface, stop,
                     CGAL::parameters::get_cost(SMS::Edge_length_cost<SurfaceMesh>())
                         .get_placement(EndpointPlacement()));
  // Every position left is an input vertex's: find which by its exact coordinates.
  std::unordered_map<PositionKey, int, PositionHash> vertex_at;
  vertex_at.reserve(mesh.positions.size());
  for (int v = mesh.vertex_count() - 1; v >= 0; --v)
    vertex_at[key_of(mesh.positions[v].x(), mesh.positions[v].y(), mesh.positions[v].z())] = v;
  std::vector<std::array<int, 3>> triangles;
  for (const auto face : surface.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (const auto v : CGAL::vertices_around_face(surface.halfedge(face), surface)) {
      const Point& p = surface.point(v);
      if (k < 3) t[k++] = vertex_at.at(key_of(p.x(), p.y(), p.z()));
    }
    triangles.push_back(t);
  }
  return triangles;
}

}  // namespace

std::optional<DecimatedMesh> decimated(const Mesh& mesh, int vertex_budget) {
  const int n = mesh.vertex_count();
  if (n <= vertex_budget) {
    DecimatedMesh whole{mesh, std::vector<int>(n)};
    std::iota(whole.fine_vertex.begin(), whole.fine_vertex.end(), 0);
    return whole;
  }
  // A closed mesh has about two triangles per vertex. meshopt is fast and may change the
  // surface (its collapses are not checked against the link condition); when cleaning
  // refuses its result, CGAL's checked collapses are taken.
  const std::size_t triangle_count = 2 * static_cast<std::size_t>(vertex_budget);
  const int euler = euler_characteristic(mesh);
  const double area = surface_area(mesh);
  if (auto fast = cleaned(mesh, euler, area, meshopt_collapses(mesh, triangle_count))) return fast;
  if (auto sure = cleaned(mesh, euler, area, cgal_collapses(mesh, triangle_count))) return sure;
  return std::nullopt;
}

}  // namespace isopart
