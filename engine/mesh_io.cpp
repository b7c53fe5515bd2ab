#include "mesh_io.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "outward_orientation.hpp"
#include "position_key.hpp"
#include "whole_file.hpp"

namespace isopart {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Polygon = std::vector<std::size_t>;
using Triangle = std::array<int, 3>;
namespace PMP = CGAL::Polygon_mesh_processing;
namespace fs = std::filesystem;

// Coordinates beyond this are refused: squared lengths and areas of such a mesh would
// overflow a double.
constexpr double max_coordinate = 1e100;
// A bounding box this many times the short edges (the 10th percentile of edge lengths) is
// absurd: vertices far from the rest (a 1e8 spike on a unit mesh, garbage coordinates),
// whose distances swamp every other in the matching. A scanned surface reaches about 1e4.
constexpr double max_extent_in_short_edges = 1e6;

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw MeshError(path + ": " + problem);
}

std::string lowercase_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::string read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot open: ") + std::strerror(errno));
  std::string bytes;
  std::error_code error;
  const auto size = fs::file_size(path, error);
  if (error) fail(path, "cannot read: " + error.message());
  bytes.resize(size);
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (in.bad() || static_cast<std::uintmax_t>(in.gcount()) != size)
    fail(path, std::string("read error: ") + std::strerror(errno));
  return bytes;
}

Eigen::Vector3d vector_of(const std::array<double, 3>& p) {
  return {p[0], p[1], p[2]};
}

// Refuses non-finite and absurdly large coordinates before anything is computed on them.
void check_coordinates(const PolygonSoup& soup, const std::string& path) {
  for (std::size_t v = 0; v < soup.points.size(); ++v)
    for (const double coordinate : soup.points[v]) {
      if (!std::isfinite(coordinate))
        fail(path, "vertex " + std::to_string(v) + " has a non-finite coordinate");
      if (std::abs(coordinate) > max_coordinate)
        fail(path, "vertex " + std::to_string(v) + " has a coordinate beyond 1e100 in magnitude");
    }
}

// Fans every polygon with more than three corners; drops polygons with fewer.
std::vector<Triangle> fan_triangulate(const PolygonSoup& soup, int& fanned) {
  std::vector<Triangle> triangles;
  triangles.reserve(soup.face_count());
  for (int f = 0; f < soup.face_count(); ++f) {
    const int* p = soup.corners.data() + soup.face_offsets[f];
    const int corners = soup.face_offsets[f + 1] - soup.face_offsets[f];
    if (corners < 3) continue;
    if (corners > 3) ++fanned;
    for (int k = 1; k + 1 < corners; ++k) triangles.push_back({p[0], p[k], p[k + 1]});
  }
  return triangles;
}

// A triangle without area: repeated or collinear corners (exact predicate), or one so thin
// that its edge lengths break the strict triangle inequality in double precision (a vertex
// far from the rest: cotangent weights of such a triangle are not defined).
bool is_degenerate(const PolygonSoup& soup, const Triangle& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const auto& a = soup.points[t[0]];
  const auto& b = soup.points[t[1]];
  const auto& c = soup.points[t[2]];
  if (CGAL::collinear(Point(a[0], a[1], a[2]), Point(b[0], b[1], b[2]), Point(c[0], c[1], c[2])))
    return true;
  const Eigen::Vector3d pa = vector_of(a), pb = vector_of(b), pc = vector_of(c);
  const double ab = (pb - pa).norm(), bc = (pc - pb).norm(), ca = (pa - pc).norm();
  return !(ab + bc > ca && bc + ca > ab && ca + ab > bc) ||
         !((pb - pa).cross(pc - pa).squaredNorm() > 0);
}

// For every point, the lowest-numbered point at the same exact position.
std::vector<int> first_point_at_same_position(const PolygonSoup& soup) {
  std::unordered_map<PositionKey, int, PositionHash> first;
  first.reserve(soup.points.size());
  std::vector<int> representative(soup.points.size());
  for (std::size_t v = 0; v < soup.points.size(); ++v) {
    const auto& p = soup.points[v];
    representative[v] =
        first.try_emplace(key_of(p[0], p[1], p[2]), static_cast<int>(v)).first->second;
  }
  return representative;
}

// The vertices of `triangles` at the position of a lower-numbered vertex (merged into it).
int merged_vertex_count(const std::vector<Triangle>& triangles,
                        const std::vector<int>& first_at_position) {
  std::vector<bool> referenced(first_at_position.size(), false);
  for (const Triangle& t : triangles)
    for (const int v : t) referenced[v] = true;
  int merged = 0;
  for (std::size_t v = 0; v < first_at_position.size(); ++v)
    if (referenced[v] && first_at_position[v] != static_cast<int>(v)) ++merged;
  return merged;
}

// True when the triangles already form an oriented 2-manifold (possibly with boundary and
// several components): around every vertex the incident triangles form one fan, wound the
// same way. Repair and orientation would then change nothing. The fan of vertex v is its
// link: triangle (v, a, b) contributes the link edge a -> b.
bool is_oriented_manifold(const std::vector<Triangle>& triangles, std::size_t point_count) {
  std::vector<int> offsets(point_count + 1, 0);
  for (const Triangle& t : triangles)
    for (const int v : t) ++offsets[v + 1];
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  std::vector<std::pair<int, int>> link(offsets.back());
  std::vector<int> fill(offsets.begin(), offsets.end() - 1);
  for (const Triangle& t : triangles)
    for (int k = 0; k < 3; ++k) link[fill[t[k]]++] = {t[(k + 1) % 3], t[(k + 2) % 3]};
  std::vector<int> targets;
  for (std::size_t v = 0; v < point_count; ++v) {
    const auto begin = link.begin() + offsets[v], end = link.begin() + offsets[v + 1];
    const auto degree = end - begin;
    if (degree == 0) continue;
    std::sort(begin, end);
    targets.clear();
    for (auto e = begin; e != end; ++e) targets.push_back(e->second);
    std::sort(targets.begin(), targets.end());
    // Each link vertex starts and ends at most one link edge (else an edge is used twice
    // in one direction: non-manifold or inconsistently wound).
    for (auto e = begin; e + 1 != end; ++e)
      if (e->first == (e + 1)->first) return false;
    if (std::adjacent_find(targets.begin(), targets.end()) != targets.end()) return false;
    int starts = 0, start = begin->first;
    for (auto e = begin; e != end; ++e)
      if (!std::binary_search(targets.begin(), targets.end(), e->first)) ++starts, start = e->first;
    if (starts > 1) return false;
    // One chain (boundary vertex) or one cycle of at least three (interior vertex).
    if (starts == 0 && degree < 3) return false;
    int current = start;
    std::ptrdiff_t steps = 0;
    for (;;) {
      const auto next = std::lower_bound(begin, end, std::pair<int, int>{current, -1});
      if (next == end || next->first != current) break;
      current = next->second;
      if (++steps > degree || current == start) break;
    }
    if (steps != degree) return false;
  }
  return true;
}

// Keeps the triangles of the connected component (through shared vertices) with most faces;
// counts the components and the vertices of each one dropped (largest first).
std::vector<Triangle> largest_component(const std::vector<Triangle>& triangles, std::size_t points,
                                        LoadReport& report) {
  std::vector<std::size_t> parent(points);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const Triangle& t : triangles)
    for (int k = 1; k < 3; ++k) parent[find(t[k])] = find(t[0]);
  std::vector<std::size_t> faces_per_root(points, 0);
  for (const Triangle& t : triangles) ++faces_per_root[find(t[0])];
  report.components = 0;
  std::size_t best_root = 0, best_count = 0;
  for (std::size_t root = 0; root < points; ++root) {
    if (faces_per_root[root] > 0) ++report.components;
    if (faces_per_root[root] > best_count) best_root = root, best_count = faces_per_root[root];
  }
  std::vector<Triangle> kept;
  kept.reserve(best_count);
  for (const Triangle& t : triangles)
    if (find(t[0]) == best_root) kept.push_back(t);
  report.dropped_piece_vertices.clear();
  report.dropped_piece_faces = static_cast<int>(triangles.size() - kept.size());
  if (report.components > 1) {
    std::vector<int> vertices_per_root(points, 0);
    std::vector<bool> counted(points, false);
    for (const Triangle& t : triangles)
      for (const int v : t)
        if (!counted[v]) counted[v] = true, ++vertices_per_root[find(v)];
    for (std::size_t root = 0; root < points; ++root)
      if (faces_per_root[root] > 0 && root != best_root)
        report.dropped_piece_vertices.push_back(vertices_per_root[root]);
    std::sort(report.dropped_piece_vertices.begin(), report.dropped_piece_vertices.end(),
              std::greater<>());
  }
  return kept;
}

// The mesh of `triangles` over `positions`, vertices numbered by first appearance;
// file_id_of_point gives each point's number in the file.
template <typename PositionOf, typename FileIdOf>
Mesh mesh_of(const std::vector<Triangle>& triangles, std::size_t point_count,
             PositionOf position_of, FileIdOf file_id_of_point) {
  Mesh mesh;
  std::vector<int> internal_of_point(point_count, -1);
  mesh.triangles.reserve(triangles.size());
  for (const Triangle& t : triangles) {
    Triangle tri{};
    for (int k = 0; k < 3; ++k) {
      int& id = internal_of_point[t[k]];
      if (id < 0) {
        id = mesh.vertex_count();
        mesh.positions.push_back(position_of(t[k]));
        mesh.file_vertex_ids.push_back(file_id_of_point(t[k]));
      }
      tri[k] = id;
    }
    mesh.triangles.push_back(tri);
  }
  return mesh;
}

// CGAL's soup repair (merge duplicate points and faces) and orientation (splitting
// non-manifold vertices), for soups that need it.
Mesh repaired_mesh(const PolygonSoup& soup, const std::vector<Triangle>& triangles,
                   const std::vector<int>& first_at_position, const std::string& path,
                   LoadReport& report) {
  std::vector<Point> points;
  points.reserve(soup.points.size());
  for (const auto& p : soup.points) points.emplace_back(p[0], p[1], p[2]);
  std::vector<Polygon> polygons;
  polygons.reserve(triangles.size());
  for (const Triangle& t : triangles)
    polygons.push_back({std::size_t(t[0]), std::size_t(t[1]), std::size_t(t[2])});
  PMP::repair_polygon_soup(points, polygons);
  if (polygons.empty()) fail(path, "degenerate: no face with non-zero area");
  const std::size_t points_before_orient = points.size();
  PMP::orient_polygon_soup(points, polygons);
  report.split_vertices = static_cast<int>(points.size() - points_before_orient);
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons)) fail(path, "non-manifold beyond repair");

  // Positions are never moved by the repairs, only merged or copied: an exact position
  // identifies the file vertex (the lowest-numbered of identical ones).
  std::unordered_map<PositionKey, int, PositionHash> file_id_of_position;
  file_id_of_position.reserve(soup.points.size());
  for (std::size_t v = 0; v < soup.points.size(); ++v) {
    const auto& p = soup.points[v];
    file_id_of_position.emplace(key_of(p[0], p[1], p[2]), first_at_position[v]);
  }
  std::vector<Triangle> repaired;
  repaired.reserve(polygons.size());
  for (const Polygon& p : polygons) repaired.push_back({int(p[0]), int(p[1]), int(p[2])});
  repaired = largest_component(repaired, points.size(), report);
  return mesh_of(
      repaired, points.size(),
      [&](int v) { return Eigen::Vector3d(points[v].x(), points[v].y(), points[v].z()); },
      [&](int v) {
        return file_id_of_position.at(key_of(points[v].x(), points[v].y(), points[v].z()));
      });
}

// Refuses a mesh whose bounding box is absurd for its edges (see max_extent_in_short_edges).
void check_extent(const Mesh& mesh, const std::string& path) {
  std::vector<double> lengths;
  lengths.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      lengths.push_back((mesh.positions[t[k]] - mesh.positions[t[(k + 1) % 3]]).norm());
  const auto short_edge = lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 10);
  std::nth_element(lengths.begin(), short_edge, lengths.end());
  const auto box = bounding_box(mesh);
  const double extent = (box[1] - box[0]).norm();
  if (extent > max_extent_in_short_edges * *short_edge) {
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, "%.1e", extent / *short_edge);
    fail(path, std::string("bounding box is ") + ratio +
                   " times the short edge lengths (vertices far from the rest?)");
  }
}

}  // namespace

PolygonSoup read_polygon_soup_file(const std::string& path) {
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (!fs::exists(status)) fail(path, "no such file");
  if (fs::is_directory(status)) fail(path, "is a folder, not a mesh file");
  if (!fs::is_regular_file(status)) fail(path, "not a regular file");
  const std::string ext = lowercase_extension(path);
  SoupFormat format = SoupFormat::off;
  if (ext == ".off")
    format = SoupFormat::off;
  else if (ext == ".obj")
    format = SoupFormat::obj;
  else if (ext == ".ply")
    format = SoupFormat::ply;
  else if (ext == ".stl")
    format = SoupFormat::stl;
  else
    fail(path, "unsupported format '" + ext + "' (expected .off, .obj, .ply or .stl)");
  PolygonSoup soup;
  {
    const std::string bytes = read_whole_file(path);
    if (bytes.empty()) fail(path, "empty file");
    try {
      soup = parse_polygon_soup(bytes, format);
    } catch (const SoupError& e) {
      fail(path, "unreadable or malformed " + ext.substr(1) + " file: " + e.what());
    }
  }
  return soup;
}

LoadedMesh load_mesh(const std::string& path) {
  return mesh_from_soup(read_polygon_soup_file(path), path);
}

LoadedMesh mesh_from_soup(const PolygonSoup& soup, const std::string& path, RepairPath repair) {
  if (soup.points.empty() || soup.face_count() == 0) fail(path, "no faces");
  check_coordinates(soup, path);

  LoadReport report;
  report.file_vertices = static_cast<int>(soup.points.size());
  report.file_faces = soup.face_count();

  std::vector<Triangle> triangles = fan_triangulate(soup, report.triangulated_polygons);
  std::erase_if(triangles, [&](const Triangle& t) { return is_degenerate(soup, t); });
  if (triangles.empty()) fail(path, "degenerate: no face with non-zero area");

  // The cheap path first: merge points at the same position (each to the lowest-numbered),
  // and when that leaves an oriented manifold, nothing else needs repair.
  const std::vector<int> first_at_position = first_point_at_same_position(soup);
  report.merged_vertices = merged_vertex_count(triangles, first_at_position);
  std::vector<Triangle> merged = triangles;
  for (Triangle& t : merged)
    for (int& v : t) v = first_at_position[v];
  Mesh mesh;
  if (repair == RepairPath::automatic && is_oriented_manifold(merged, soup.points.size())) {
    merged = largest_component(merged, soup.points.size(), report);
    mesh = mesh_of(
        merged, soup.points.size(), [&](int v) { return vector_of(soup.points[v]); },
        [](int v) { return v; });
  } else {
    report.repaired = true;
    mesh = repaired_mesh(soup, triangles, first_at_position, path, report);
  }
  if (mesh.face_count() == 0) fail(path, "no faces");
  check_extent(mesh, path);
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
  std::ostringstream out;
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
  try {
    write_whole_file(path, out.view());
  } catch (const std::runtime_error& e) {
    throw MeshError(e.what());
  }
}

}  // namespace isopart
