#include "outward_orientation.hpp"

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace isopart {
namespace {

bool is_closed(const Mesh& mesh) {
  // Every undirected edge of a closed mesh is shared by an even number of faces.
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) edges.emplace_back(std::minmax(t[k], t[(k + 1) % 3]));
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if ((j - i) % 2 != 0) return false;
    i = j;
  }
  return true;
}

// Six times the signed volume enclosed by the faces, from cones with apex at the centroid.
double cone_volume_from_centroid(const Mesh& mesh) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : mesh.positions) centroid += p;
  centroid /= mesh.vertex_count();
  double volume = 0;
  for (const auto& t : mesh.triangles)
    volume += (mesh.positions[t[0]] - centroid)
                  .dot((mesh.positions[t[1]] - centroid).cross(mesh.positions[t[2]] - centroid));
  return volume;
}

// Sum over probe vertices of n_v . (p_v - mean of the surface within `radius` of p_v):
// positive where the surface bends away from its normals (convex, outward normals). Probes
// and the surface around them are strided subsets of the vertices, so the cost does not
// grow with the mesh beyond the normals.
double local_convexity(const Mesh& mesh, double radius) {
  constexpr int probes = 2000, references = 4000;
  const std::vector<Eigen::Vector3d> normals = vertex_normals(mesh);
  const int n = mesh.vertex_count();
  const int probe_stride = std::max(1, n / probes);
  const int reference_stride = std::max(1, n / references);
  double vote = 0;
  for (int v = 0; v < n; v += probe_stride) {
    const Eigen::Vector3d& p = mesh.positions[v];
    Eigen::Vector3d sum = p;
    int count = 1;
    for (int u = 0; u < n; u += reference_stride)
      if ((mesh.positions[u] - p).squaredNorm() < radius * radius) {
        sum += mesh.positions[u];
        ++count;
      }
    vote += normals[v].dot(p - sum / count);
  }
  return vote;
}

}  // namespace

bool faces_point_inward(const Mesh& mesh) {
  if (mesh.vertex_count() == 0 || mesh.triangles.empty()) return false;
  if (is_closed(mesh)) return cone_volume_from_centroid(mesh) < 0;
  const auto box = bounding_box(mesh);
  return local_convexity(mesh, 0.1 * (box[1] - box[0]).norm()) < 0;
}

bool orient_outward(Mesh& mesh) {
  if (!faces_point_inward(mesh)) return false;
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  return true;
}

}  // namespace isopart
