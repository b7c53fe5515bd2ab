#include "mesh_io.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>

namespace isopart {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Polygon = std::vector<std::size_t>;
namespace PMP = CGAL::Polygon_mesh_processing;

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw MeshError(path + ": " + problem);
}

std::string lowercase_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// Fans every polygon with more than three corners; drops polygons with fewer.
std::vector<Polygon> fan_triangulate(const std::vector<Polygon>& polygons, int& fanned) {
  std::vector<Polygon> triangles;
  triangles.reserve(polygons.size());
  for (const Polygon& p : polygons) {
    if (p.size() < 3) continue;
    if (p.size() > 3) ++fanned;
    for (std::size_t k = 1; k + 1 < p.size(); ++k) triangles.push_back({p[0], p[k], p[k + 1]});
  }
  return triangles;
}

// Keeps the faces of the connected component (through shared vertices) with most faces.
std::vector<Polygon> largest_component(const std::vector<Polygon>& triangles, std::size_t points,
                                       int& components) {
  std::vector<std::size_t> parent(points);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const Polygon& t : triangles)
    for (int k = 1; k < 3; ++k) parent[find(t[k])] = find(t[0]);
  std::map<std::size_t, std::size_t> faces_per_root;
  for (const Polygon& t : triangles) ++faces_per_root[find(t[0])];
  components = static_cast<int>(faces_per_root.size());
  std::size_t best_root = 0, best_count = 0;
  for (const auto& [root, count] : faces_per_root)
    if (count > best_count) best_root = root, best_count = count;
  std::vector<Polygon> kept;
  for (const Polygon& t : triangles)
    if (find(t[0]) == best_root) kept.push_back(t);
  return kept;
}

// Flips every face when the normals point inward on the whole: the volume of the cones
// from the centroid to the faces is then negative (for a closed mesh, exactly its signed
// volume; for a scanned piece of a body, the same test on the open surface).
bool orient_outward(Mesh& mesh) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : mesh.positions) centroid += p;
  centroid /= mesh.vertex_count();
  double volume = 0;
  for (const auto& t : mesh.triangles)
    volume += (mesh.positions[t[0]] - centroid)
                  .dot((mesh.positions[t[1]] - centroid).cross(mesh.positions[t[2]] - centroid));
  if (volume >= 0) return false;
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  return true;
}

}  // namespace

LoadedMesh load_mesh(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) fail(path, "no such file");
  if (std::filesystem::file_size(path) == 0) fail(path, "empty file");
  const std::string ext = lowercase_extension(path);
  if (ext != ".off" && ext != ".obj" && ext != ".ply" && ext != ".stl")
    fail(path, "unsupported format '" + ext + "' (expected .off, .obj, .ply or .stl)");

  std::vector<Point> points;
  std::vector<Polygon> polygons;
  bool read_ok = false;
  try {
    read_ok = CGAL::IO::read_polygon_soup(path, points, polygons, CGAL::parameters::verbose(false));
  } catch (const std::exception& e) {
    read_ok = false;
  }
  if (!read_ok) fail(path, "unreadable or malformed " + ext.substr(1) + " file");
  if (points.empty() || polygons.empty()) fail(path, "no faces");
  for (const Polygon& p : polygons)
    for (std::size_t v : p)
      if (v >= points.size()) fail(path, "face refers to a vertex that does not exist");

  LoadReport report;
  report.file_vertices = static_cast<int>(points.size());
  report.file_faces = static_cast<int>(polygons.size());

  // Positions are never moved by the repairs below, only merged or copied: an exact
  // position identifies the file vertex (the lowest-numbered of identical ones).
  std::map<std::array<double, 3>, int> file_id_of_position;
  for (std::size_t v = 0; v < points.size(); ++v)
    file_id_of_position.emplace(std::array<double, 3>{points[v].x(), points[v].y(), points[v].z()},
                                static_cast<int>(v));

  polygons = fan_triangulate(polygons, report.triangulated_polygons);
  // Drop degenerate triangles: repeated corners or collinear corners (exact predicate).
  std::erase_if(polygons, [&](const Polygon& t) {
    return t[0] == t[1] || t[1] == t[2] || t[0] == t[2] ||
           CGAL::collinear(points[t[0]], points[t[1]], points[t[2]]);
  });
  PMP::repair_polygon_soup(points, polygons);
  if (polygons.empty()) fail(path, "degenerate: no face with non-zero area");

  const std::size_t points_before_orient = points.size();
  PMP::orient_polygon_soup(points, polygons);
  report.split_vertices = static_cast<int>(points.size() - points_before_orient);
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons)) fail(path, "non-manifold beyond repair");

  polygons = largest_component(polygons, points.size(), report.components);

  Mesh mesh;
  std::vector<int> internal_of_point(points.size(), -1);
  for (const Polygon& t : polygons) {
    std::array<int, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      int& id = internal_of_point[t[k]];
      if (id < 0) {
        id = mesh.vertex_count();
        const Point& p = points[t[k]];
        mesh.positions.emplace_back(p.x(), p.y(), p.z());
        mesh.file_vertex_ids.push_back(file_id_of_position.at({p.x(), p.y(), p.z()}));
      }
      tri[k] = id;
    }
    mesh.triangles.push_back(tri);
  }
  if (mesh.face_count() == 0) fail(path, "no faces");
  report.reoriented_outward = orient_outward(mesh);
  std::vector<int> distinct = mesh.file_vertex_ids;
  std::sort(distinct.begin(), distinct.end());
  const auto kept_file_vertices = std::unique(distinct.begin(), distinct.end()) - distinct.begin();
  report.dropped_vertices = report.file_vertices - static_cast<int>(kept_file_vertices);
  report.dropped_faces = std::max(0, report.file_faces - mesh.face_count());
  return {std::move(mesh), report};
}

void write_off(const Mesh& mesh, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw MeshError(path + ": cannot open for writing");
  out.precision(17);
  out << "OFF\n" << mesh.vertex_count() << ' ' << mesh.face_count() << " 0\n";
  for (const auto& p : mesh.positions) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  for (const auto& t : mesh.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  if (!out) throw MeshError(path + ": write failed");
}

void write_colored_ply(const Mesh& mesh, const std::vector<std::array<unsigned char, 3>>& colors,
                       const std::string& path) {
  std::ofstream out(path);
  if (!out) throw MeshError(path + ": cannot open for writing");
  out << "ply\nformat ascii 1.0\nelement vertex " << mesh.vertex_count()
      << "\nproperty float x\nproperty float y\nproperty float z\n"
         "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      << "element face " << mesh.face_count() << "\nproperty list uchar int vertex_indices\n"
      << "end_header\n";
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    const auto& p = mesh.positions[v];
    const auto& c = colors[v];
    out << float(p.x()) << ' ' << float(p.y()) << ' ' << float(p.z()) << ' ' << int(c[0]) << ' '
        << int(c[1]) << ' ' << int(c[2]) << '\n';
  }
  for (const auto& t : mesh.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  if (!out) throw MeshError(path + ": write failed");
}

}  // namespace isopart
