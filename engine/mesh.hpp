// A triangle mesh as a plain value: positions, triangles, and the map back to the
// vertex numbering of the file it came from.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

namespace isopart {

struct Mesh {
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::array<int, 3>> triangles;
  // file_vertex_ids[v] = the 0-based number, in the input file, of internal vertex v.
  // Empty means identity (a mesh made in memory).
  std::vector<int> file_vertex_ids;

  int vertex_count() const { return static_cast<int>(positions.size()); }
  int face_count() const { return static_cast<int>(triangles.size()); }
  int file_vertex_id(int v) const { return file_vertex_ids.empty() ? v : file_vertex_ids[v]; }
};

// Sum of triangle areas.
double surface_area(const Mesh& mesh);

// Per-vertex unit normals, area-weighted average of incident face normals (right-hand
// rule on the triangle winding).
std::vector<Eigen::Vector3d> vertex_normals(const Mesh& mesh);

// Axis-aligned bounding box corners {min, max}.
std::array<Eigen::Vector3d, 2> bounding_box(const Mesh& mesh);

// Inverse of file_vertex_ids: file vertex number -> internal vertex, -1 where the vertex
// was dropped while cleaning. Size = 1 + the largest file number.
std::vector<int> internal_vertex_of_file_vertex(const Mesh& mesh);

// Uniformly scaled copy (positions * factor); connectivity and file ids unchanged.
Mesh scaled(const Mesh& mesh, double factor);

}  // namespace isopart
