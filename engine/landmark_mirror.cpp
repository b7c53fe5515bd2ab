// Landmark distance fields, then a visit in order of distance from the landmarks with a
// descent per vertex over the edge graph.
#include "landmark_mirror.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>

namespace isopart {

namespace {

// The landmarks (each vertex once) and, for each, the index of its partner.
struct Landmarks {
  std::vector<int> vertices;
  std::vector<int> partner;
};

Landmarks landmarks_of(const std::vector<std::pair<int, int>>& pairs, int vertex_count) {
  Landmarks l;
  std::map<int, int> index;
  auto add = [&](int v) {
    if (v < 0 || v >= vertex_count)
      throw std::invalid_argument("mirror_from_landmarks: landmark vertex out of range");
    const auto [it, inserted] = index.emplace(v, static_cast<int>(l.vertices.size()));
    if (inserted) l.vertices.push_back(v), l.partner.push_back(-1);
    return it->second;
  };
  for (const auto& [a, b] : pairs) {
    const int i = add(a), j = add(b);
    l.partner[i] = j;
    l.partner[j] = i;
  }
  return l;
}

}  // namespace

std::vector<int> mirror_from_landmarks(const Mesh& mesh, const GeodesicSolver& solver,
                                       const std::vector<std::pair<int, int>>& landmark_pairs) {
  if (landmark_pairs.empty())
    throw std::invalid_argument("mirror_from_landmarks: no landmark pairs");
  const int n = mesh.vertex_count();
  const Landmarks l = landmarks_of(landmark_pairs, n);
  const int m = static_cast<int>(l.vertices.size());
  const std::vector<std::vector<double>> field = solver.distances_from_each(l.vertices);
  // descriptor[v * m + k] = g(v, landmark k); wanted[v * m + k] = g(v, partner of k).
  std::vector<double> descriptor(static_cast<std::size_t>(n) * m), wanted(descriptor.size());
  for (int v = 0; v < n; ++v)
    for (int k = 0; k < m; ++k) {
      descriptor[static_cast<std::size_t>(v) * m + k] = field[k][v];
      wanted[static_cast<std::size_t>(v) * m + k] = field[l.partner[k]][v];
    }
  auto cost = [&](int v, int u) {
    double sum = 0;
    for (int k = 0; k < m; ++k) {
      const double d = descriptor[static_cast<std::size_t>(u) * m + k] -
                       wanted[static_cast<std::size_t>(v) * m + k];
      sum += d * d;
    }
    return sum;
  };
  const EdgeGraph graph = edge_graph(mesh);
  // Steepest descent from `start` over the edge graph.
  auto descend = [&](int v, int start) {
    int u = start;
    double best = cost(v, u);
    for (int at = -1; at != u;) {
      at = u;  // the best neighbour of `at` becomes u, if better than `at`
      for (int e = graph.offsets[at]; e < graph.offsets[at + 1]; ++e)
        if (const double c = cost(v, graph.neighbours[e]); c < best)
          best = c, u = graph.neighbours[e];
    }
    return std::pair{u, best};
  };

  std::vector<int> nearest(n, 0);
  std::vector<double> nearest_distance(n, std::numeric_limits<double>::infinity());
  for (int v = 0; v < n; ++v)
    for (int k = 0; k < m; ++k)
      if (field[k][v] < nearest_distance[v]) nearest_distance[v] = field[k][v], nearest[v] = k;
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return nearest_distance[a] < nearest_distance[b]; });

  std::vector<int> mirror(n, -1);
  for (int k = 0; k < m; ++k) mirror[l.vertices[k]] = l.vertices[l.partner[k]];
  for (const int v : order) {
    if (mirror[v] >= 0) continue;
    std::pair<int, double> best = descend(v, l.vertices[l.partner[nearest[v]]]);
    for (int e = graph.offsets[v]; e < graph.offsets[v + 1]; ++e)
      if (const int image = mirror[graph.neighbours[e]]; image >= 0)
        if (const auto found = descend(v, image); found.second < best.second) best = found;
    mirror[v] = best.first;
  }
  return mirror;
}

}  // namespace isopart
