// Edge matching by sorted vertex pairs; Dijkstra with a binary heap.
#include "mesh_adjacency.hpp"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <queue>
#include <unordered_map>
#include <utility>

namespace isopart::synth {

namespace {

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

}  // namespace

MeshAdjacency mesh_adjacency(const Mesh& mesh) {
  MeshAdjacency adjacency;
  const int faces = mesh.face_count();
  adjacency.across.assign(faces, {-1, -1, -1});
  std::unordered_map<std::uint64_t, std::pair<int, int>> first_side;  // edge -> (face, side)
  std::unordered_map<std::uint64_t, int> count;
  first_side.reserve(3 * faces);
  for (int f = 0; f < faces; ++f)
    for (int i = 0; i < 3; ++i) {
      const auto& t = mesh.triangles[f];
      const std::uint64_t key = edge_key(t[i], t[(i + 1) % 3]);
      const int seen = count[key]++;
      if (seen == 0) {
        first_side[key] = {f, i};
      } else if (seen == 1) {
        const auto [g, j] = first_side[key];
        adjacency.across[f][i] = g;
        adjacency.across[g][j] = f;
      } else {  // non-manifold edge: cut it everywhere
        const auto [g, j] = first_side[key];
        const int h = adjacency.across[g][j];
        if (h >= 0)
          for (auto& side : adjacency.across[h])
            if (side == g) side = -1;
        adjacency.across[g][j] = -1;
      }
    }
  adjacency.offsets.assign(mesh.vertex_count() + 1, 0);
  for (const auto& t : mesh.triangles)
    for (const int v : t) ++adjacency.offsets[v + 1];
  for (int v = 0; v < mesh.vertex_count(); ++v) adjacency.offsets[v + 1] += adjacency.offsets[v];
  adjacency.faces_of_vertex.resize(adjacency.offsets.back());
  std::vector<int> fill(adjacency.offsets.begin(), adjacency.offsets.end() - 1);
  for (int f = 0; f < faces; ++f)
    for (const int v : mesh.triangles[f]) adjacency.faces_of_vertex[fill[v]++] = f;
  return adjacency;
}

std::vector<bool> border_vertices(const Mesh& mesh, const MeshAdjacency& adjacency) {
  std::vector<bool> border(mesh.vertex_count(), false);
  for (int f = 0; f < mesh.face_count(); ++f)
    for (int i = 0; i < 3; ++i)
      if (adjacency.across[f][i] < 0) {
        border[mesh.triangles[f][i]] = true;
        border[mesh.triangles[f][(i + 1) % 3]] = true;
      }
  return border;
}

std::vector<double> edge_graph_distances(const Mesh& mesh, const std::vector<int>& sources,
                                         double max_distance) {
  const int n = mesh.vertex_count();
  std::vector<std::vector<int>> neighbors(n);
  for (const auto& t : mesh.triangles)
    for (int i = 0; i < 3; ++i) {
      neighbors[t[i]].push_back(t[(i + 1) % 3]);
      neighbors[t[(i + 1) % 3]].push_back(t[i]);
    }
  std::vector<double> distance(n, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (const int s : sources) {
    distance[s] = 0;
    queue.emplace(0.0, s);
  }
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > distance[v]) continue;
    for (const int w : neighbors[v]) {
      const double candidate = d + (mesh.positions[v] - mesh.positions[w]).norm();
      if (candidate < distance[w] && candidate <= max_distance) {
        distance[w] = candidate;
        queue.emplace(candidate, w);
      }
    }
  }
  return distance;
}

}  // namespace isopart::synth
