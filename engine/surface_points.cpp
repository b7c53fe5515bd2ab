#include "surface_points.hpp"

#include <algorithm>
#include <limits>

namespace isopart {

SurfacePoints surface_points(const Mesh& mesh, const std::vector<Eigen::Vector3d>& normals,
                             int count) {
  SurfacePoints points;
  const int n = mesh.vertex_count();
  if (n == 0 || count <= 0) return points;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : mesh.positions) centroid += p;
  centroid /= n;
  int next = 0;
  for (int v = 1; v < n; ++v)
    if ((mesh.positions[v] - centroid).squaredNorm() >
        (mesh.positions[next] - centroid).squaredNorm())
      next = v;
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
  for (int k = 0; k < std::min(count, n); ++k) {
    points.positions.push_back(mesh.positions[next]);
    points.normals.push_back(normals[next]);
    const Eigen::Vector3d chosen = mesh.positions[next];
    int farthest = 0;
    for (int v = 0; v < n; ++v) {
      nearest[v] = std::min(nearest[v], (mesh.positions[v] - chosen).squaredNorm());
      if (nearest[v] > nearest[farthest]) farthest = v;
    }
    next = farthest;
  }
  return points;
}

}  // namespace isopart
