#include "scan_boundary.hpp"

#include <algorithm>
#include <map>
#include <utility>

namespace isopart {

std::vector<int> boundary_vertices(const Mesh& mesh) {
  // An undirected edge seen once is on the boundary.
  std::vector<std::pair<int, int>> edges;
  edges.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) edges.emplace_back(std::minmax(t[k], t[(k + 1) % 3]));
  std::sort(edges.begin(), edges.end());
  std::vector<int> vertices;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) {
      vertices.push_back(edges[i].first);
      vertices.push_back(edges[i].second);
    }
    i = j;
  }
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  return vertices;
}

std::vector<double> boundary_distances(const Mesh& mesh, const std::vector<int>& boundary,
                                       const std::vector<int>& vertices) {
  std::vector<double> distances(vertices.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < vertices.size(); ++i)
    for (const int b : boundary)
      distances[i] =
          std::min(distances[i], (mesh.positions[vertices[i]] - mesh.positions[b]).norm());
  return distances;
}

}  // namespace isopart
