#include "edge_distances.hpp"

#include <functional>
#include <queue>
#include <utility>

namespace isopart {

namespace {

using Entry = std::pair<double, int>;
using MinQueue = std::priority_queue<Entry, std::vector<Entry>, std::greater<>>;

}  // namespace

WeightedEdgeGraph weighted_edge_graph(const Mesh& mesh) {
  WeightedEdgeGraph weighted{edge_graph(mesh), {}};
  const EdgeGraph& g = weighted.graph;
  weighted.lengths.reserve(g.neighbours.size());
  for (int v = 0; v < weighted.vertex_count(); ++v)
    for (int e = g.offsets[v]; e < g.offsets[v + 1]; ++e)
      weighted.lengths.push_back((mesh.positions[v] - mesh.positions[g.neighbours[e]]).norm());
  return weighted;
}

std::vector<float> edge_distances_within(const WeightedEdgeGraph& graph, int source,
                                         double radius) {
  const EdgeGraph& g = graph.graph;
  std::vector<double> distance(graph.vertex_count(), std::numeric_limits<double>::infinity());
  MinQueue queue;
  distance[source] = 0;
  queue.emplace(0.0, source);
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > distance[v]) continue;
    for (int e = g.offsets[v]; e < g.offsets[v + 1]; ++e) {
      const double candidate = d + graph.lengths[e];
      const int w = g.neighbours[e];
      if (candidate <= radius && candidate < distance[w]) {
        distance[w] = candidate;
        queue.emplace(candidate, w);
      }
    }
  }
  return {distance.begin(), distance.end()};
}

std::vector<double> edge_distances_to(const WeightedEdgeGraph& graph, int source,
                                      const std::vector<int>& targets) {
  const EdgeGraph& g = graph.graph;
  std::vector<double> distance(graph.vertex_count(), std::numeric_limits<double>::infinity());
  std::vector<char> wanted(graph.vertex_count(), 0);
  int remaining = 0;
  for (const int t : targets)
    if (!wanted[t]) wanted[t] = 1, ++remaining;
  MinQueue queue;
  distance[source] = 0;
  queue.emplace(0.0, source);
  while (!queue.empty() && remaining > 0) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > distance[v]) continue;
    if (wanted[v]) wanted[v] = 0, --remaining;
    for (int e = g.offsets[v]; e < g.offsets[v + 1]; ++e) {
      const double candidate = d + graph.lengths[e];
      if (candidate < distance[g.neighbours[e]]) {
        distance[g.neighbours[e]] = candidate;
        queue.emplace(candidate, g.neighbours[e]);
      }
    }
  }
  std::vector<double> out;
  out.reserve(targets.size());
  for (const int t : targets) out.push_back(distance[t]);
  return out;
}

}  // namespace isopart
