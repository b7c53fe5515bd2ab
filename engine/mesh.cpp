#include "mesh.hpp"

#include <algorithm>

namespace isopart {

double surface_area(const Mesh& mesh) {
  double area = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.positions[t[0]];
    area += 0.5 * (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a).norm();
  }
  return area;
}

std::vector<Eigen::Vector3d> vertex_normals(const Mesh& mesh) {
  std::vector<Eigen::Vector3d> normals(mesh.positions.size(), Eigen::Vector3d::Zero());
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.positions[t[0]];
    // Unnormalised cross product = 2 * area * unit normal: area weighting for free.
    const Eigen::Vector3d n = (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a);
    for (int v : t) normals[v] += n;
  }
  for (auto& n : normals) {
    const double length = n.norm();
    if (length > 0) n /= length;
  }
  return normals;
}

std::array<Eigen::Vector3d, 2> bounding_box(const Mesh& mesh) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(0), hi = lo;
  if (!mesh.positions.empty()) lo = hi = mesh.positions[0];
  for (const auto& p : mesh.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

std::vector<int> internal_vertex_of_file_vertex(const Mesh& mesh) {
  int largest = -1;
  for (int v = 0; v < mesh.vertex_count(); ++v) largest = std::max(largest, mesh.file_vertex_id(v));
  std::vector<int> inverse(largest + 1, -1);
  // A file vertex split while repairing non-manifold spots maps to its first copy.
  for (int v = mesh.vertex_count() - 1; v >= 0; --v) inverse[mesh.file_vertex_id(v)] = v;
  return inverse;
}

Mesh scaled(const Mesh& mesh, double factor) {
  Mesh copy = mesh;
  for (auto& p : copy.positions) p *= factor;
  return copy;
}

}  // namespace isopart
